// Ray / bilinear patch intersection on planar, near-planar and strongly twisted
// patches, with ordinary and grazing rays, in double and in float.
#include "HexVolumeTestUtilities.h"
#include "vtkHexVolumeNumerics.h"

#include <cmath>
#include <cstdlib>
#include <random>
#include <string>

namespace hvn = vtkHexVolumeNumerics;

namespace
{
template <typename T>
struct Stats
{
  int Rays = 0;
  int Missed = 0;
  double WorstResidual = 0.0; // |P(u,v) - (o + t d)| / size at the found hit
  double WorstPosition = 0.0; // distance of the found hit to the aimed point / size
};

template <typename T>
Stats<T> Shoot(const hvn::Vec3<double> qd[4], double grazing, std::mt19937& rng, int rays)
{
  using V = hvn::Vec3<T>;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const V q00(qd[0]), q10(qd[1]), q11(qd[2]), q01(qd[3]);
  Stats<T> stats;
  for (int r = 0; r < rays; ++r)
  {
    // Aim at an interior point (away from the edges, where the slack decides).
    const double u = 0.02 + 0.96 * uniform(rng), v = 0.02 + 0.96 * uniform(rng);
    const hvn::Vec3<double> target = hvn::BilinearPatchPoint(qd[0], qd[1], qd[2], qd[3], u, v);
    hvn::Vec3<double> n = glm::normalize(hvn::BilinearPatchNormal(qd[0], qd[1], qd[2], qd[3], u, v));
    // A direction making angle `grazing` (radians, from the tangent plane) or a random steep one.
    hvn::Vec3<double> tangent = glm::normalize(glm::cross(n, hvn::Vec3<double>(0.3, 0.7, 0.2)));
    const double angle = grazing > 0 ? grazing : 0.2 + 1.2 * uniform(rng);
    const hvn::Vec3<double> d = glm::normalize(std::cos(angle) * tangent - std::sin(angle) * n);
    const hvn::Vec3<double> o = target - 2.0 * d;
    hvn::PatchHit<T> hits[2];
    const int count = hvn::IntersectRayBilinearPatch(V(o), V(d), q00, q10, q11, q01, T(1e-6), hits);
    ++stats.Rays;
    int best = -1;
    double bestDistance = 1e300;
    for (int h = 0; h < count; ++h)
    {
      const hvn::Vec3<double> onRay = o + double(hits[h].t) * d;
      const double distance = glm::length(onRay - target);
      if (distance < bestDistance)
      {
        bestDistance = distance;
        best = h;
      }
    }
    if (best < 0 || bestDistance > 1e-2)
    {
      ++stats.Missed;
      continue;
    }
    const hvn::Vec3<double> onPatch =
      hvn::BilinearPatchPoint(qd[0], qd[1], qd[2], qd[3], double(hits[best].u), double(hits[best].v));
    const hvn::Vec3<double> onRay = o + double(hits[best].t) * d;
    stats.WorstResidual = std::max(stats.WorstResidual, glm::length(onPatch - onRay));
    stats.WorstPosition = std::max(stats.WorstPosition, bestDistance);
  }
  return stats;
}
}

int TestBilinearPatch(int, char*[])
{
  std::mt19937 rng(5);
  struct Patch
  {
    const char* Name;
    hvn::Vec3<double> Q[4]; // q00, q10, q11, q01
  };
  const Patch patches[] = {
    { "planar square", { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 } } },
    { "planar trapezoid", { { 0, 0, 0 }, { 1, 0, 0 }, { 0.7, 0.8, 0 }, { 0.2, 0.9, 0 } } },
    { "near-planar", { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 1e-7 }, { 0, 1, 0 } } },
    { "mildly twisted", { { 0, 0, 0 }, { 1, 0, 0.1 }, { 1, 1, 0 }, { 0, 1, 0.1 } } },
    { "strongly twisted", { { 0, 0, 0 }, { 1, 0, 1 }, { 1, 1, 0 }, { 0, 1, 1 } } },
    { "saddle, off-origin", { { 1e3, 2e3, 0 }, { 1e3 + 1, 2e3, 0.5 }, { 1e3 + 1.2, 2e3 + 1, 0 }, { 1e3, 2e3 + 1.1, 0.6 } } },
  };
  for (const Patch& p : patches)
  {
    for (double grazing : { 0.0, 1e-2, 1e-3 })
    {
      const Stats<double> sd = Shoot<double>(p.Q, grazing, rng, 2000);
      const Stats<float> sf = Shoot<float>(p.Q, grazing, rng, 2000);
      std::cout << p.Name << ", grazing " << grazing << ": double missed " << sd.Missed << "/" << sd.Rays
                << " residual " << sd.WorstResidual << "; float missed " << sf.Missed << "/" << sf.Rays
                << " residual " << sf.WorstResidual << " position " << sf.WorstPosition << "\n";
      HV_CHECK(sd.Missed == 0, p.Name << ": double missed " << sd.Missed << " rays at grazing " << grazing);
      HV_CHECK(sd.WorstResidual < 1e-9, p.Name << ": double residual " << sd.WorstResidual);
      HV_CHECK(sd.WorstPosition < 1e-8, p.Name << ": double position error " << sd.WorstPosition);
      // Float: the GPU's precision. Grazing rays magnify position errors by 1/angle.
      // Float: the GPU's precision, for coordinates of order 1 (the mapper uploads
      // points relative to the mesh centre, which is why). Grazing rays magnify
      // position errors by 1/angle.
      if (std::abs(p.Q[0].x) > 10)
      {
        continue;
      }
      const double floatBound = 2e-5 / std::max(grazing, 0.05);
      HV_CHECK(sf.Missed == 0, p.Name << ": float missed " << sf.Missed << " rays at grazing " << grazing);
      HV_CHECK(sf.WorstPosition < floatBound, p.Name << ": float position error " << sf.WorstPosition << " > " << floatBound);
    }
  }
  // A ray beside the patch misses it; one through a twisted patch twice hits it twice.
  {
    hvn::PatchHit<double> hits[2];
    const hvn::Vec3<double> q00(0, 0, 0), q10(1, 0, 0), q11(1, 1, 0), q01(0, 1, 0);
    HV_CHECK(hvn::IntersectRayBilinearPatch(hvn::Vec3<double>(2, 2, 1), hvn::Vec3<double>(0, 0, -1), q00, q10, q11,
               q01, 1e-10, hits) == 0,
      "ray beside the square");
    const hvn::Vec3<double> t00(0, 0, 0), t10(1, 0, 1), t11(1, 1, 0), t01(0, 1, 1);
    // The saddle z = u + v - 2uv is crossed twice by the line x = y = s, z = 0.45 + ... :
    // along the diagonal u = v = s, z = 2s - 2s^2, which a horizontal line z = 0.3 meets twice.
    const int n = hvn::IntersectRayBilinearPatch(hvn::Vec3<double>(-1, -1, 0.3), hvn::Vec3<double>(1, 1, 0), t00,
      t10, t11, t01, 1e-10, hits);
    HV_CHECK(n == 2 && hits[0].t < hits[1].t, "twisted patch: " << n << " hits");
    for (int h = 0; h < n; ++h)
    {
      const double s = -1 + hits[h].t;
      HV_CHECK(std::abs(2 * s - 2 * s * s - 0.3) < 1e-12, "twisted hit at s = " << s);
    }
  }
  return EXIT_SUCCESS;
}
