float4x4 WorldViewProj;
float3 LightDir = {0.0, 0.0, -1.0};
float4 Tint[2] = {1, 0.5, 0.25, 1, 0, 0, 0, 0};
struct VS_OUT { float4 pos : POSITION; float4 color : COLOR0; float2 uv : TEXCOORD0; };
VS_OUT main(float4 pos : POSITION, float3 normal : NORMAL, float2 uv : TEXCOORD0)
{
    VS_OUT o;
    o.pos = mul(pos, WorldViewProj);
    o.color = saturate(dot(normal, -LightDir)).xxxx * Tint[0] + Tint[1];
    o.uv = uv;
    return o;
}
