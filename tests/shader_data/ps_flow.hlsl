sampler2D tex : register(s2);
sampler3D vol;
float4 k[3];
int n;
bool b;
float4 main(float2 t : TEXCOORD0, float3 w : TEXCOORD3, float face : VFACE, float2 vpos : VPOS) : COLOR
{
    float4 acc = 0;
    for (int i = 0; i < n; i++) acc += tex2Dlod(tex, float4(t * i, 0, i)) * k[i % 3];
    if (b) acc += tex3D(vol, w);
    if (acc.x > 0.5) discard;
    return face > 0 ? acc : ddx(acc) + ddy(acc) + vpos.xyxy;
}
