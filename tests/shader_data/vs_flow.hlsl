row_major float4x3 Bones[4];
int Count;
bool UseFog;
float4 Fog = {0.5, 2, 0, 0};
struct S { float4 a; float2 b; };
S Params;
void main(float4 pos : POSITION, float4 idx : BLENDINDICES, out float4 opos : POSITION, out float fog : FOG, out float4 c : COLOR1)
{
    float3 p = 0;
    for (int k = 0; k < Count; k++) p += mul(pos, Bones[(int)idx[k % 4]]);
    opos = float4(p, 1) + Params.a;
    fog = UseFog ? Fog.x * p.z : Params.b.y;
    c = sin(pos.x) * Fog.y;
}
