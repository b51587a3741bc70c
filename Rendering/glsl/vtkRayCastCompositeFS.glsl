// Composite pass of a resumable resolve: the finished rays' premultiplied RGBA over
// what is already drawn (the blend function is premultiplied "over").
layout(rgba32f, binding = 1) readonly uniform image2D Result;
uniform vec4 Viewport; // lower-left x, y and size in window pixels

layout(location = 0) out vec4 fragOutput0;

void main()
{
  vec4 premultiplied = imageLoad(Result, ivec2(gl_FragCoord.xy - Viewport.xy));
  if (premultiplied == vec4(0.0))
  {
    discard;
  }
  fragOutput0 = premultiplied;
}
