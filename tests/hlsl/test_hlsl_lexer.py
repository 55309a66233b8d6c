"""The lexer: token kinds, literal forms and positions (1-based line and column)."""

from d3dx.hlsl.diagnostics import Diagnostics
from d3dx.hlsl.lexer import tokenize

from hlsl_helpers import kinds


def test_literals_with_suffixes_hex_and_octal():
    assert kinds("1 1u 0x1F 017 1.5 .5h 2.f 1e3 1.5e-3L 3l") == [
        ("int", "1"), ("int", "1u"), ("int", "0x1F"), ("int", "017"), ("float", "1.5"),
        ("float", ".5h"), ("float", "2.f"), ("float", "1e3"), ("float", "1.5e-3L"),
        ("int", "3l")]


def test_keywords_identifiers_and_type_names():
    # float4 is a predeclared type name, not a reserved word; `float` is one
    assert kinds("float float4 sampler_state technique pass myVar _x1") == [
        ("keyword", "float"), ("ident", "float4"), ("keyword", "sampler_state"),
        ("keyword", "technique"), ("keyword", "pass"), ("ident", "myVar"), ("ident", "_x1")]


def test_operators_longest_match_first():
    assert [t for _, t in kinds("a<<=b>>=c<=d==e!=f&&g||h++ --i+=j :: k##l")] == [
        "a", "<<=", "b", ">>=", "c", "<=", "d", "==", "e", "!=", "f", "&&", "g", "||", "h",
        "++", "--", "i", "+=", "j", "::", "k", "##", "l"]


def test_names_may_hold_double_colons():
    # fxc: `return a::b;` is "undeclared identifier 'a::b'"; `a :: b` a syntax error at `::`
    assert kinds("a::b ::c d::1x e:: ::f g::::h i:j") == [
        ("ident", "a::b"), ("ident", "::c"), ("ident", "d::1x"), ("ident", "e"), ("punct", "::"),
        ("ident", "::f"), ("ident", "g"), ("punct", "::"), ("ident", "::h"), ("ident", "i"),
        ("punct", ":"), ("ident", "j")]


def test_strings_keep_escapes_and_comments_are_space():
    assert kinds('s = "a\\"b"; // c\n/* d */ t') == [
        ("ident", "s"), ("punct", "="), ("string", '"a\\"b"'), ("punct", ";"), ("ident", "t")]


def test_positions_lines_columns_and_line_starts():
    toks = tokenize("float4 p;\n  return p.x;", "memory")
    assert [(t.text, t.loc.line, t.loc.column, t.bol) for t in toks] == [
        ("float4", 1, 1, True), ("p", 1, 8, False), (";", 1, 9, False),
        ("return", 2, 3, True), ("p", 2, 10, False), (".", 2, 11, False),
        ("x", 2, 12, False), (";", 2, 13, False)]
    assert str(toks[3].loc) == "memory(2,3)"


def test_splices_join_lines_and_keep_original_positions():
    toks = tokenize("#define X a \\\n + b\nc")
    assert [(t.text, t.loc.line, t.loc.column, t.bol) for t in toks] == [
        ("#", 1, 1, True), ("define", 1, 2, False), ("X", 1, 9, False), ("a", 1, 11, False),
        ("+", 2, 2, False), ("b", 2, 4, False), ("c", 3, 1, True)]


def test_a_comment_spanning_lines_does_not_start_a_new_line():
    toks = tokenize("a /* x\ny */ b\nc")
    assert [(t.text, t.bol) for t in toks] == [("a", True), ("b", False), ("c", True)]


def test_unterminated_comment_is_X1001_at_the_end_of_the_file():
    d = Diagnostics()
    tokenize("/* abc\n", "memory", d)
    assert d.text() == "memory(2,1): error X1001: comment continues past end of file\n"


def test_space_flags():
    toks = tokenize("a(b) c")
    assert [t.space for t in toks] == [False, False, False, False, True]
