// Boundary pass: faces are planar, so the rasteriser's coverage is exact; record where
// the pixel's ray meets the face's plane, entering or leaving the mesh.
flat in uint vCellFace;
flat in vec4 vPlane; // outward

//VTK::TetrahedralRayCastCommon::Dec

void main()
{
  vec3 o, d;
  PixelRay(gl_FragCoord.xy, o, d);
  float facing;
  float t = PlaneHit(vPlane, o, d, facing);
  if (facing == 0.0 || !(t >= 0.0 && t <= 1.0))
  {
    return;
  }
  AppendCrossing(ViewportPixel(gl_FragCoord.xy), t, vCellFace, facing < 0.0);
}
