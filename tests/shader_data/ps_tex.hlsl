sampler2D tex;
samplerCUBE env;
float4 tint;
float4 main(float2 t : TEXCOORD0, float3 r : TEXCOORD1, float4 col : COLOR0) : COLOR
{
    return tex2D(tex, t) * tint * col + texCUBE(env, r);
}
