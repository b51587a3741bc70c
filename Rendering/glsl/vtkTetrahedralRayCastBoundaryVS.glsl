// Boundary pass: the boundary triangles, three vertices each, fetched by index; the
// face's outward plane computed as the resolve computes it (FacePlane), once per vertex
// rather than per fragment.

//VTK::TetrahedralRayCastCommon::Dec

flat out uint vCellFace;
flat out vec4 vPlane;
void main()
{
  uint corner = uint(gl_VertexID) % 3u;
  uvec4 words = BoundaryFace(uint(gl_VertexID) / 3u);
  vCellFace = words.x;
  vec3 a = PointAt(words.y & ~HV_NEGATIVE_BIT).xyz;
  vec3 b = PointAt(words.z & ~HV_NEGATIVE_BIT).xyz;
  vec3 c = PointAt(words.w & ~HV_NEGATIVE_BIT).xyz;
  vPlane = OutwardSign(int(words.x & 3u), (words.y & HV_NEGATIVE_BIT) != 0u) * FacePlane(a, b, c);
  vec3 p = corner == 0u ? a : (corner == 1u ? b : c);
  gl_Position = ModelToNDC * vec4(p, 1.0);
}
