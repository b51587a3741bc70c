// Boundary pass: cover every pixel whose centre ray may hit the boundary face. The
// bilinear patch lies in the convex hull of its corners, so its projection lies in the
// screen bounding box of the projected corners; the box is grown by one pixel so that a
// ray through an edge shared by two faces reaches the fragment shader of both (the
// rasteriser's rounding decides edge pixels differently from the exact intersection,
// which then picks the face). A face reaching behind the camera is drawn as the four
// triangles of its corners instead, which GL clips.
layout(points) in;
layout(triangle_strip, max_vertices = 12) out;
flat in uint vBoundaryFace[];
flat out uint gCellFace;

//VTK::HexahedralRayCastCommon::Dec

void EmitTriangle(vec4 a, vec4 b, vec4 c, uint cellFace)
{
  gCellFace = cellFace;
  gl_Position = a;
  EmitVertex();
  gCellFace = cellFace;
  gl_Position = b;
  EmitVertex();
  gCellFace = cellFace;
  gl_Position = c;
  EmitVertex();
  EndPrimitive();
}

void main()
{
  uint cellFace = BoundaryFace(vBoundaryFace[0]);
  uint cell = cellFace >> 3;
  int face = int(cellFace & 7u);
  vec4 p[4];
  bool inFront = true;
  for (int k = 0; k < 4; ++k)
  {
    uint id = CellWord(cell, uint(kHexFaces[4 * face + k])) & HV_ID_MASK;
    p[k] = ModelToNDC * vec4(PointAt(id), 1.0);
    inFront = inFront && p[k].w > 0.0;
  }
  if (!inFront)
  {
    EmitTriangle(p[0], p[1], p[2], cellFace);
    EmitTriangle(p[0], p[2], p[3], cellFace);
    EmitTriangle(p[0], p[1], p[3], cellFace);
    EmitTriangle(p[1], p[2], p[3], cellFace);
    return;
  }
  vec2 lo = vec2(1e30);
  vec2 hi = vec2(-1e30);
  for (int k = 0; k < 4; ++k)
  {
    vec2 s = p[k].xy / p[k].w;
    lo = min(lo, s);
    hi = max(hi, s);
  }
  vec2 pixel = 2.0 / Viewport.zw; // one pixel in NDC
  lo -= pixel;
  hi += pixel;
  EmitTriangle(vec4(lo.x, lo.y, 0.0, 1.0), vec4(hi.x, lo.y, 0.0, 1.0), vec4(hi.x, hi.y, 0.0, 1.0), cellFace);
  EmitTriangle(vec4(lo.x, lo.y, 0.0, 1.0), vec4(hi.x, hi.y, 0.0, 1.0), vec4(lo.x, hi.y, 0.0, 1.0), cellFace);
}
