// Composite pass of a resumable resolve: the finished rays' premultiplied RGBA over
// what is already drawn (the blend function is premultiplied "over").
layout(rgba32f, binding = 1) readonly uniform image2D Result;
uniform vec4 Viewport;     // lower-left x, y and size in window pixels
uniform int SampleSpacing; // 1: one ray per pixel; s > 1: a coarse grid of samples

layout(location = 0) out vec4 fragOutput0;

// Sample k of a coarse grid was cast through the centre of viewport pixel
// s * k + s / 2 (clamped to the viewport; vtkRayCastResumeCommon.glsl): a pixel is the
// bilinear interpolation of its four nearest samples. Premultiplied colours
// interpolate without dark fringes at the mesh's silhouette.
vec4 Reconstruct(vec2 pixel)
{
  float s = float(SampleSpacing);
  ivec2 last = (ivec2(Viewport.zw) + SampleSpacing - 1) / SampleSpacing - 1;
  vec2 u = (pixel - float(SampleSpacing / 2)) / s;
  vec2 f = u - floor(u);
  ivec2 k0 = clamp(ivec2(floor(u)), ivec2(0), last);
  ivec2 k1 = clamp(ivec2(floor(u)) + 1, ivec2(0), last);
  vec4 bottom = mix(imageLoad(Result, k0), imageLoad(Result, ivec2(k1.x, k0.y)), f.x);
  vec4 top = mix(imageLoad(Result, ivec2(k0.x, k1.y)), imageLoad(Result, k1), f.x);
  return mix(bottom, top, f.y);
}

void main()
{
  vec2 pixel = floor(gl_FragCoord.xy - Viewport.xy);
  // At spacing 1 exactly the pixel's own ray, as without coarse sampling.
  vec4 premultiplied = SampleSpacing == 1 ? imageLoad(Result, ivec2(pixel)) : Reconstruct(pixel);
  if (premultiplied == vec4(0.0))
  {
    discard;
  }
  fragOutput0 = premultiplied;
}
