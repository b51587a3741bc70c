// Boundary pass: the boundary triangles, three vertices each, fetched by index.

//VTK::TetrahedralRayCastCommon::Dec

flat out uint vCellFace;
void main()
{
  uint face = uint(gl_VertexID) / 3u;
  uint corner = uint(gl_VertexID) % 3u;
  vCellFace = floatBitsToUint(BoundaryWord(face, 0u));
  vec3 p = vec3(BoundaryWord(face, 1u + 3u * corner), BoundaryWord(face, 2u + 3u * corner),
    BoundaryWord(face, 3u + 3u * corner));
  gl_Position = ModelToNDC * vec4(p, 1.0);
}
