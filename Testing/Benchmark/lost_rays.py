"""Rays the hexahedral mapper counts as lost or stopped by its step limit, per frame, on
the built-in mesh refined to (r, 4r, r) cells, seen as the benchmark sees it (three
frames, 20 degrees of azimuth apart). The README's figures for llvmpipe come from it:

    source build/hexvolume-env.sh
    xvfb-run -a /usr/bin/python3 Testing/Benchmark/lost_rays.py --resolution 40 63 --size 256
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vtk  # noqa: E402
import hexvolume  # noqa: E402
import hexvolume_bench as bench  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--resolution", type=int, nargs="+", default=[29, 40])
    parser.add_argument("--size", type=int, default=256)
    parser.add_argument("--frames", type=int, default=3)
    args = parser.parse_args()
    prop = bench.volume_property(bench.test_mesh(), "Scalar")
    for r in args.resolution:
        grid = bench.test_mesh((r, 4 * r, r))
        window = vtk.vtkRenderWindow()
        window.SetSize(args.size, args.size)
        window.SetMultiSamples(0)
        renderer = vtk.vtkRenderer()
        window.AddRenderer(renderer)
        mapper = hexvolume.vtkHexahedralRayCastMapper()
        mapper.SetInputData(grid)
        volume = vtk.vtkVolume()
        volume.SetMapper(mapper)
        volume.SetProperty(prop)
        renderer.AddVolume(volume)
        bench.aim_camera(renderer.GetActiveCamera(), grid.GetBounds())
        for frame in range(args.frames):
            if frame:
                renderer.GetActiveCamera().Azimuth(20)
            window.Render()
            print("%8d cells, %dx%d, frame %d: lost %d, step limit %d, cell segments %d" % (
                grid.GetNumberOfCells(), args.size, args.size, frame, mapper.GetLastNumberOfLostRays(),
                mapper.GetLastNumberOfStepLimitHits(), mapper.GetLastNumberOfCellSegments()), flush=True)
        window.Finalize()


if __name__ == "__main__":
    main()
