#version 450 core
// Boundary pass: cover the screen footprint of a boundary face. The bilinear patch
// lies in the convex hull of its four corners, so its projection lies in the hull of
// the projected corners: two triangles when the projected quad is convex, else all
// four corner triangles (their union is the hull; duplicates are dropped later).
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
  uint cellFace = BoundaryFaces[vBoundaryFace[0]];
  uint cell = cellFace >> 3;
  int face = int(cellFace & 7u);
  vec4 p[4];
  bool inFront = true;
  for (int k = 0; k < 4; ++k)
  {
    uint id = Cells[8u * cell + uint(kHexFaces[4 * face + k])] & kIdMask;
    p[k] = ModelToNDC * vec4(Points[3u * id], Points[3u * id + 1u], Points[3u * id + 2u], 1.0);
    inFront = inFront && p[k].w > 0.0;
  }
  bool convex = false;
  if (inFront)
  {
    vec2 s[4];
    for (int k = 0; k < 4; ++k)
    {
      s[k] = p[k].xy / p[k].w;
    }
    float signs = 0.0;
    convex = true;
    for (int k = 0; k < 4; ++k)
    {
      vec2 e0 = s[(k + 1) % 4] - s[k];
      vec2 e1 = s[(k + 2) % 4] - s[(k + 1) % 4];
      float z = e0.x * e1.y - e0.y * e1.x;
      convex = convex && z != 0.0 && (signs == 0.0 || sign(z) == signs);
      signs = sign(z);
    }
  }
  EmitTriangle(p[0], p[1], p[2], cellFace);
  EmitTriangle(p[0], p[2], p[3], cellFace);
  if (!convex)
  {
    EmitTriangle(p[0], p[1], p[3], cellFace);
    EmitTriangle(p[1], p[2], p[3], cellFace);
  }
}
