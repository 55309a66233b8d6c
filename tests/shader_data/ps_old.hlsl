sampler2D a;
sampler2D b;
float4 c0v;
float4 main(float2 t0 : TEXCOORD0, float2 t1 : TEXCOORD1, float4 d : COLOR0) : COLOR
{
    float4 x = tex2D(a, t0);
    float4 y = tex2D(b, t1);
    return lerp(x, y, d.a) * c0v + (x.a > 0.5 ? y : x);
}
