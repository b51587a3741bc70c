#!/usr/bin/python3
"""HexVolume speed/accuracy benchmark (run by scripts/bench).

For each dataset and method: a fixed camera path (azimuth steps around the mesh),
first frame timed apart (uploads, table builds), then the median and maximum time per
frame over the path; GPU bytes uploaded; and the error of the first frame against
vtkHexahedralReferenceRenderer. Errors are measured on 8-bit RGB images over a black
background (the framebuffer against the reference composited the same way), over
all pixels and channels, in units of 1/255. VTK's own mappers render the same data
as users get them (tetrahedralised, or resampled), with the same transfer function
(for vtkGPUVolumeRayCastMapper the opacity is converted to its convention:
alpha_img = 1 - exp(-alpha), docs/optical-model.md).

The profile series (--profile, or --series profile) renders the camera path again with
the mesh mappers' Profile switch on (vtkMeshRayCastMapper): per frame the GPU time of
each pass (GL_TIME_ELAPSED: boundary, resolve, composite), the dispatches, and what
the profile shader variant counts (segments, pieces, patch tests, transfer-function
and psi-table floats read, covered pixels); each value is the median over the path,
and the work is given per covered pixel and per segment.

The gpu-match series renders one 128^3 grid, resampled from a real dataset, with
regular-post and with vtkGPUVolumeRayCastMapper at the same sample distance in the
same window, alternately at every camera position, and reports the ratio of their
median times per frame.

The largest series (not in the default run; issue 18) renders the built-in mesh at
R x 4R x R cells (--largest-resolution, default 136: 1.006*10^7 cells) at 256x256 with the
hexahedral methods, its arrays split over storage blocks past the GL's block limit.
The long-rays series renders the built-in mesh refined to 63x252x63 and 80x320x80
cells at 256x256, looking along its long (angular) direction as
TestHexahedralRayCastMapperLongRays does (parallel projection along the chords of the
band 0.55 <= |x| <= 0.75, level and tilted by 10 degrees), with hex-quadrature-4 and
hex-adaptive, and reports the rays lost, stopped by the step limit and truncated, and
the cell segments per pixel.

Writes results.csv, results.md and PNG plots to the output folder (default bench/).
Speeds are ratios from one run on one machine: read them as such.
"""
import argparse
import csv
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
import vtk  # noqa: F401  (ParaView's VTK: every module this script names)
from vtkmodules.util.numpy_support import vtk_to_numpy

import hexvolume

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))


# ----------------------------------------------------------------------------
# Datasets

def read_mesh(path):
    reader = hexvolume.vtkHexahedralMeshReader()
    reader.SetFileName(path)
    reader.Update()
    grid = vtk.vtkUnstructuredGrid()
    grid.ShallowCopy(reader.GetOutput())
    return grid


def test_mesh(resolution=None):
    source = hexvolume.vtkHexahedralTestMeshSource()
    if resolution:
        source.SetResolution(*resolution)
    source.Update()
    grid = vtk.vtkUnstructuredGrid()
    grid.ShallowCopy(source.GetOutput())
    return grid


# The files the real datasets are read from (the built-in mesh has none: the CLI makes it).
DATASET_FILES = {
    "bluntfin": ("bluntfin", "bluntfin.vts"),
    "disk_out_ref": ("disk_out_ref", "disk_out_ref.vtu"),
    "office": ("office", "office.binary.vtk"),
}


def datasets(data_dir, names):
    table = {
        "builtin": (lambda: test_mesh(), "Scalar"),
        "bluntfin": (lambda: read_mesh(os.path.join(data_dir, "bluntfin", "bluntfin.vts")), "Density"),
        "disk_out_ref": (lambda: read_mesh(os.path.join(data_dir, "disk_out_ref", "disk_out_ref.vtu")), "Temp"),
        "office": (lambda: read_mesh(os.path.join(data_dir, "office", "office.binary.vtk")), "scalars"),
    }
    for name in names:
        make, array = table[name]
        yield name, make(), array


def volume_property(grid, array):
    """ParaView's default map (cool to warm, diverging; opacity ramp 0 to 1) and the
    unit distance hexvolume-render uses (bounds diagonal / cells^(1/3))."""
    lo, hi = grid.GetPointData().GetArray(array).GetRange()
    color = vtk.vtkColorTransferFunction()
    color.SetColorSpaceToDiverging()
    color.AddRGBPoint(lo, 0.231, 0.299, 0.754)
    color.AddRGBPoint(0.5 * (lo + hi), 0.865, 0.865, 0.865)
    color.AddRGBPoint(hi, 0.706, 0.016, 0.150)
    opacity = vtk.vtkPiecewiseFunction()
    opacity.AddPoint(lo, 0.0)
    opacity.AddPoint(hi, 1.0)
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetInterpolationTypeToLinear()
    b = grid.GetBounds()
    diagonal = math.sqrt((b[1] - b[0]) ** 2 + (b[3] - b[2]) ** 2 + (b[5] - b[4]) ** 2)
    prop.SetScalarOpacityUnitDistance(diagonal / max(grid.GetNumberOfCells(), 1) ** (1.0 / 3.0))
    return prop


def image_mapper_property(prop, array_range):
    """The same optical model in vtkGPUVolumeRayCastMapper's opacity convention."""
    converted = vtk.vtkVolumeProperty()
    hexvolume.vtkLinearizedTransferFunction.ToImageMapperConvention(prop, array_range[0], array_range[1], converted)
    return converted


def aim_camera(camera, bounds):
    center = [0.5 * (bounds[2 * c] + bounds[2 * c + 1]) for c in range(3)]
    radius = 0.5 * math.sqrt(sum((bounds[2 * c + 1] - bounds[2 * c]) ** 2 for c in range(3)))
    distance = radius / math.sin(math.radians(15.0))
    camera.SetViewAngle(30.0)
    camera.SetFocalPoint(center)
    camera.SetPosition(center[0], center[1] - distance, center[2])
    camera.SetViewUp(0, 0, 1)
    camera.Azimuth(30.0)
    camera.Elevation(25.0)
    camera.OrthogonalizeViewUp()
    camera.SetClippingRange(max(distance - 1.05 * radius, 1e-3 * distance), distance + 1.05 * radius)


# ----------------------------------------------------------------------------
# Methods: each returns (mapper, property, preprocessing seconds, statistics function)

# The hexahedral methods' error tolerance where a series does not set one (--error-tolerance;
# None: the mapper's default).
SERIES_TOLERANCE = None


def hexahedral(order=None, tolerance=None):
    """The hexahedral mapper: adaptive linear (order None) or quadrature; at `tolerance`,
    else SERIES_TOLERANCE, else the mapper's default error tolerance."""
    def make(grid, array, prop):
        mapper = hexvolume.vtkHexahedralRayCastMapper()
        mapper.SetInputData(grid)
        if order is None:
            mapper.SetIntegrationMethodToAdaptiveLinear()
        else:
            mapper.SetIntegrationMethodToQuadrature()
            mapper.SetQuadratureOrder(order)
        chosen = tolerance if tolerance is not None else SERIES_TOLERANCE
        if chosen is not None:
            mapper.SetErrorTolerance(chosen)
        select(mapper, array)
        return mapper, prop, 0.0, lambda: hexvolume_stats(mapper, mapper.GetUploadedBytesPerCell())
    return make


def tetrahedral(five):
    def make(grid, array, prop):
        start = time.perf_counter()
        split = hexvolume.vtkHexahedraToTetrahedra()
        split.SetInputData(grid)
        split.SetSplitMode(split.FIVE if five else split.SIX)
        split.Update()
        prep = time.perf_counter() - start
        mapper = hexvolume.vtkTetrahedralRayCastMapper()
        mapper.SetInputData(split.GetOutput())
        select(mapper, array)
        return mapper, prop, prep, lambda: hexvolume_stats(mapper, mapper.GetUploadedBytesPerOriginalCell())
    return make


def resample(grid, n):
    start = time.perf_counter()
    f = vtk.vtkResampleToImage()
    f.SetInputDataObject(grid)
    f.SetSamplingDimensions(n, n, n)
    f.Update()
    image = vtk.vtkImageData()
    image.ShallowCopy(f.GetOutput())
    return image, time.perf_counter() - start


def regular(n, preintegrated):
    def make(grid, array, prop):
        image, prep = resample(grid, n)
        mapper = hexvolume.vtkRegularGridRayCastMapper()
        mapper.SetInputData(image)
        h = min(image.GetSpacing())
        if preintegrated:
            mapper.SetClassificationToPreIntegrated()
            mapper.SetSampleDistance(h)
        else:
            mapper.SetClassificationToPost()
            mapper.SetSampleDistance(0.5 * h)
        select(mapper, array)
        cells = grid.GetNumberOfCells()
        return mapper, prop, prep, lambda: {
            "bytes_per_cell": mapper.GetUploadedBytes() / cells, "bytes_total": mapper.GetUploadedBytes(),
            "table_build_s": mapper.GetLastTableBuildTime() if preintegrated else ""}
    return make


def vtk_tetrahedralised(mapper_class):
    def make(grid, array, prop):
        start = time.perf_counter()
        tets = vtk.vtkDataSetTriangleFilter()
        tets.SetInputData(grid)
        tets.TetrahedraOnlyOn()
        tets.Update()
        prep = time.perf_counter() - start
        mapper = mapper_class()
        mapper.SetInputData(tets.GetOutput())
        select(mapper, array)
        return mapper, prop, prep, lambda: {}
    return make


def vtk_zsweep(grid, array, prop):
    mapper = vtk.vtkUnstructuredGridVolumeZSweepMapper()
    mapper.SetInputData(grid)
    select(mapper, array)
    return mapper, prop, 0.0, lambda: {}


def vtk_gpu(n):
    def make(grid, array, prop):
        image, prep = resample(grid, n)
        mapper = vtk.vtkGPUVolumeRayCastMapper()
        mapper.SetInputData(image)
        mapper.AutoAdjustSampleDistancesOff()
        mapper.SetSampleDistance(0.5 * min(image.GetSpacing()))
        select(mapper, array)
        rng = grid.GetPointData().GetArray(array).GetRange()
        return mapper, image_mapper_property(prop, rng), prep, lambda: {}
    return make


def select(mapper, array):
    mapper.SetScalarModeToUsePointFieldData()
    mapper.SelectScalarArray(array)


def hexvolume_stats(mapper, per_cell):
    return {"bytes_per_cell": per_cell, "bytes_total": mapper.GetUploadedBytes(),
            "lost_rays": mapper.GetLastNumberOfLostRays(), "cell_segments": mapper.GetLastNumberOfCellSegments(),
            "storage_blocks": mapper.GetNumberOfStorageBlocks(), "largest_block": mapper.GetLargestStorageBlock()}


QUADRATURE_ORDERS = (1, 2, 4, 8, 16)


def hexvolume_rows(regular_sizes):
    """HexVolume's rows, in the order of its method table (vtkHexVolumeMapper), each
    method with the settings the benchmark sweeps: quadrature orders, grid sizes. The
    rows keep the names of earlier runs (hex-quadrature-4, regular-post-128, ...)."""
    table = hexvolume.vtkHexVolumeMapper
    sweeps = {
        "quadrature": lambda: [("hex-quadrature-%d" % n, hexahedral(n)) for n in QUADRATURE_ORDERS],
        "adaptive": lambda: [("hex-adaptive", hexahedral(None))],
        "tet5": lambda: [("tet5", tetrahedral(True))],
        "tet6": lambda: [("tet6", tetrahedral(False))],
        "regular-post": lambda: [("regular-post-%d" % n, regular(n, False)) for n in regular_sizes],
        "regular-preint": lambda: [("regular-preint-%d" % n, regular(n, True)) for n in regular_sizes],
    }
    names = [table.GetMethodName(m) for m in range(table.GetNumberOfMethods())]
    unknown = [n for n in names if n not in sweeps]
    if unknown:
        sys.exit("hexvolume_bench.py: no benchmark rows for the method(s) %s of vtkHexVolumeMapper" % ", ".join(unknown))
    return [row for name in names for row in sweeps[name]()]


def methods(regular_sizes, gpu_size):
    m = [(name, "HexVolume", make) for name, make in hexvolume_rows(regular_sizes)]
    m.append(("vtk-projected-tetrahedra", "VTK", vtk_tetrahedralised(vtk.vtkProjectedTetrahedraMapper)))
    m.append(("vtk-bunyk-raycast", "VTK", vtk_tetrahedralised(vtk.vtkUnstructuredGridVolumeRayCastMapper)))
    m.append(("vtk-zsweep", "VTK", vtk_zsweep))
    m.append(("vtk-gpu-resampled-%d" % gpu_size, "VTK", vtk_gpu(gpu_size)))
    return m


# The benchmark's rows of VTK's mappers and the CLI methods that render the same.
CLI_METHODS = {"vtk-projected-tetrahedra": "vtk-projected-tetrahedra", "vtk-bunyk-raycast": "vtk-bunyk",
               "vtk-zsweep": "vtk-zsweep", "vtk-gpu-resampled": "vtk-gpu-resampled"}


def cli_method(bench_name):
    """The hexvolume-render method (and its --resample) of a benchmark row, or None."""
    base, _, n = bench_name.rpartition("-")
    if base == "vtk-gpu-resampled" and n.isdigit():
        return "vtk-gpu-resampled", "%sx%sx%s" % (n, n, n)
    return (CLI_METHODS[bench_name], None) if bench_name in CLI_METHODS else None


def measure_cli(rows, data_dir, dataset, array, frames):
    """The CLI's VTK-mapper methods against the benchmark's rows for them, in the same
    run: same data, transfer function, camera path, image size and reference tolerance.
    One row per method: the CLI's times and errors, and their ratio / difference to the row's."""
    exe = shutil.which("hexvolume-render")
    matched = []
    for row in [r for r in rows if r["series"] == "accuracy" and r["dataset"] == dataset]:
        method = cli_method(row["method"])
        if not method or not exe:
            continue
        name, resample = method
        args = [exe] + ([os.path.join(data_dir, *DATASET_FILES[dataset])] if dataset in DATASET_FILES else [])
        args += ["--array", array, "--method", name, "--size", "%dx%d" % (row["size"], row["size"]), "--frames",
                 str(frames), "--camera-path", "--compare-reference", "--tolerance", "1e-5", "--json",
                 "--output", os.path.join(tempfile.gettempdir(), "hexvolume-cli-match.png")]
        if resample:
            args += ["--resample", resample]
        p = subprocess.run(args, capture_output=True, text=True)
        if p.returncode != 0:
            matched.append({"series": "cli-match", "dataset": dataset, "method": row["method"], "family": "CLI",
                            "size": row["size"], "errors": 1})
            print("  cli %-22s exit %d: %s" % (name, p.returncode, p.stderr.strip()), flush=True)
            continue
        info = json.loads(p.stdout)
        matched.append({"series": "cli-match", "dataset": dataset, "cells": row["cells"], "method": row["method"],
                        "family": "CLI", "size": row["size"], "first_frame_s": info["first_frame_s"],
                        "median_frame_s": info["time_per_frame_s"], "rmse": info["rmse"],
                        "max_error": info["max_error"],
                        "time_ratio": info["time_per_frame_s"] / row["median_frame_s"],
                        "rmse_difference": info["rmse"] - row["rmse"], "errors": 0})
        print("  cli %-22s median %7.3f s (%.2fx the row's)  RMSE %6.2f /255 (row %.2f)" % (
            name, info["time_per_frame_s"], matched[-1]["time_ratio"], info["rmse"], row["rmse"]), flush=True)
    return matched


# ----------------------------------------------------------------------------
# Rendering and measuring

class Stage:
    """One offscreen window for the whole run (several windows in one process are
    fragile under Xvfb), one renderer, one volume whose mapper changes."""

    def __init__(self, size):
        self.window = vtk.vtkRenderWindow()
        self.window.SetOffScreenRendering(1)
        self.window.SetMultiSamples(0)
        self.renderer = vtk.vtkRenderer()
        self.renderer.SetBackground(0, 0, 0)
        self.window.AddRenderer(self.renderer)
        self.volume = vtk.vtkVolume()
        self.renderer.AddVolume(self.volume)
        self.errors = []
        self.resize(size)

    def resize(self, size):
        self.size = size
        self.window.SetSize(size, size)

    def render(self):
        start = time.perf_counter()
        self.window.Render()
        self.window.WaitForCompletion()
        return time.perf_counter() - start

    def grab(self):
        grab = vtk.vtkWindowToImageFilter()
        grab.SetInput(self.window)
        grab.SetInputBufferTypeToRGB()
        grab.ReadFrontBufferOff()
        grab.ShouldRerenderOff()
        grab.Update()
        image = vtk.vtkImageData()
        image.DeepCopy(grab.GetOutput())
        return image

    def renderer_string(self):
        text = self.window.ReportCapabilities() or ""
        for line in text.splitlines():
            if "renderer string" in line:
                return line.split(":", 1)[1].strip()
        return "unknown"


def watch_errors(obj, sink):
    def on_error(caller, event):
        sink.append("%s: %s" % (caller.GetClassName(), event))
    obj.AddObserver("ErrorEvent", on_error)
    obj.AddObserver("WarningEvent", lambda c, e: None)


def reference_image(grid, array, prop, camera, size, tolerance):
    renderer = hexvolume.vtkHexahedralReferenceRenderer()
    renderer.SetInputData(grid)
    renderer.SetInputArrayToProcess(0, 0, 0, 0, array)
    renderer.SetVolumeProperty(prop)
    renderer.SetCamera(camera)
    renderer.SetImageSize(size, size)
    renderer.SetErrorTolerance(tolerance)
    renderer.Update()
    over = hexvolume.vtkPremultipliedOverBackground()
    over.SetInputConnection(renderer.GetOutputPort())
    over.Update()
    image = vtk.vtkImageData()
    image.DeepCopy(over.GetOutput())
    return image, renderer.GetLastRenderTime()


def errors_8bit(a, b):
    x = vtk_to_numpy(a.GetPointData().GetScalars()).astype(np.float64)[:, :3]
    y = vtk_to_numpy(b.GetPointData().GetScalars()).astype(np.float64)[:, :3]
    rmse = float(np.sqrt(np.mean((x - y) ** 2)))
    psnr = float("inf") if rmse == 0 else 20.0 * math.log10(255.0 / rmse)
    return rmse, float(np.max(np.abs(x - y))), psnr


def rss_mib():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return 0.0


def measure(stage, grid, array, prop, make, frames, reference=None):
    """Render the camera path with one method; return a row of measurements."""
    camera = stage.renderer.GetActiveCamera()
    aim_camera(camera, grid.GetBounds())
    errors = []
    mapper, method_prop, prep, stats = make(grid, array, prop)
    watch_errors(mapper, errors)
    stage.volume.SetMapper(mapper)
    stage.volume.SetProperty(method_prop)
    first = stage.render()
    row = {"prep_s": prep, "first_frame_s": first}
    if reference is not None:
        row["rmse"], row["max_error"], row["psnr"] = errors_8bit(stage.grab(), reference)
    times = []
    for _ in range(frames):
        camera.Azimuth(360.0 / frames)
        times.append(stage.render())
    row["median_frame_s"] = statistics.median(times)
    row["max_frame_s"] = max(times)
    row["fps"] = 1.0 / row["median_frame_s"]
    row.update(stats())
    row["rss_mib"] = rss_mib()
    row["errors"] = len(errors)
    mapper.ReleaseGraphicsResources(stage.window)
    stage.volume.SetMapper(None)
    return row


# The mesh mappers' profile (vtkMeshRayCastMapper::SetProfile), per frame.
PROFILE_GETTERS = {
    "boundary_s": "GetLastBoundaryPassTime", "resolve_s": "GetLastResolvePassTime",
    "composite_s": "GetLastCompositePassTime", "dispatches": "GetLastNumberOfDispatches",
    "crossings": "GetLastNumberOfCrossings", "covered_pixels": "GetLastNumberOfCoveredPixels",
    "cell_segments": "GetLastNumberOfCellSegments", "pieces": "GetLastNumberOfIntegratedPieces",
    "patch_tests": "GetLastNumberOfPatchTests", "tf_reads": "GetLastNumberOfTransferFunctionReads",
    "psi_reads": "GetLastNumberOfPsiTableReads", "mapped_points": "GetLastNumberOfMappedPoints"}
# The rows the profile series profiles when --methods does not choose them.
PROFILE_METHODS = ("hex-adaptive", "hex-quadrature-4", "tet5")


def is_mesh_row(name):
    """Rows drawn by a vtkMeshRayCastMapper (the ones with a Profile switch)."""
    return name.startswith("hex-") or name.startswith("tet")


def lit_pixels(image):
    rgb = vtk_to_numpy(image.GetPointData().GetScalars())[:, :3]
    return int(np.count_nonzero(rgb.any(axis=1)))


def measure_profile(stage, grid, array, prop, make, frames):
    """The camera path with the mapper's Profile on: the median of each pass time and
    counter over the frames after the first (which compiles the profile variant), and
    the work per covered pixel and per segment. The tetrahedral resolve counts no
    pieces, patch tests or covered pixels: its covered pixels are the lit pixels
    (over black) of each frame, read back after the frame's time is taken, marked so."""
    camera = stage.renderer.GetActiveCamera()
    aim_camera(camera, grid.GetBounds())
    errors = []
    mapper, method_prop, _, stats = make(grid, array, prop)
    mapper.ProfileOn()
    watch_errors(mapper, errors)
    stage.volume.SetMapper(mapper)
    stage.volume.SetProperty(method_prop)
    row = {"first_frame_s": stage.render()}
    count_lit = not mapper.GetLastNumberOfCoveredPixels()
    times, values, lit = [], {k: [] for k in PROFILE_GETTERS}, []
    for _ in range(frames):
        camera.Azimuth(360.0 / frames)
        times.append(stage.render())
        for key, getter in PROFILE_GETTERS.items():
            values[key].append(getattr(mapper, getter)())
        if count_lit:
            lit.append(lit_pixels(stage.grab()))
    row["median_frame_s"] = statistics.median(times)
    # Times: the median; counts: the lower median, a count one of the frames had.
    row.update({k: statistics.median(v) if k.endswith("_s") else statistics.median_low(v) for k, v in values.items()})
    if not row["patch_tests"]:
        for key in ("pieces", "patch_tests", "tf_reads", "psi_reads", "mapped_points"):
            row[key] = ""  # not counted by this resolve (the tetrahedral one)
    row["covered_source"] = "counted"
    if count_lit:
        row["covered_pixels"] = statistics.median_low(lit)
        row["covered_source"] = "lit"
    row["passes_s"] = row["boundary_s"] + row["resolve_s"] + row["composite_s"]

    def per(a, b, scale=1.0):
        return scale * row[a] / row[b] if row[a] != "" and row[b] else ""
    row["segments_per_pixel"] = per("cell_segments", "covered_pixels")
    row["resolve_us_per_pixel"] = per("resolve_s", "covered_pixels", 1e6)
    row["resolve_ns_per_segment"] = per("resolve_s", "cell_segments", 1e9)
    for key in ("pieces", "patch_tests", "tf_reads", "psi_reads", "mapped_points"):
        row[key + "_per_segment"] = per(key, "cell_segments")
    row["lost_rays"] = stats().get("lost_rays", 0)
    row["errors"] = len(errors)
    mapper.ReleaseGraphicsResources(stage.window)
    stage.volume.SetMapper(None)
    return row


# The long-rays series: the band of chords the view shows (centre x, half width) and
# the tilts of the view, as in TestHexahedralRayCastMapperLongRays.
LONG_RAYS_BAND = (-0.6, 0.15)
LONG_RAYS_TILTS = (0.0, 10.0)
LONG_RAYS_SIZE = 256
# The largest series' image size (issue 18).
LARGEST_SIZE = 256


# The desired update rate of the interactive series: vtkRenderWindowInteractor's
# default while the camera moves (frames per second).
INTERACTIVE_RATE = 15.0


def measure_interactive(stage, grid, array, prop, make, frames):
    """One view, still frames (VTK's still update rate) and interactive ones (the
    window's desired update rate INTERACTIVE_RATE, the mapper auto-adjusting its image
    sample distance): the median time of each, their ratio, the distance chosen, and
    the interactive image's RMSE against the still one."""
    camera = stage.renderer.GetActiveCamera()
    aim_camera(camera, grid.GetBounds())
    errors = []
    mapper, method_prop, _, _ = make(grid, array, prop)
    watch_errors(mapper, errors)
    stage.volume.SetMapper(mapper)
    stage.volume.SetProperty(method_prop)
    still_rate = stage.window.GetDesiredUpdateRate()
    stage.render()  # compiles and uploads

    def frames_at(rate):
        stage.window.SetDesiredUpdateRate(rate)
        stage.render()  # the mapper's cost estimate at this rate settles
        times = []
        for _ in range(frames):
            camera.Modified()
            times.append(stage.render())
        return statistics.median(times), stage.grab(), mapper.GetLastImageSampleDistance()

    still_s, still_image, still_distance = frames_at(still_rate)
    interactive_s, interactive_image, distance = frames_at(INTERACTIVE_RATE)
    stage.window.SetDesiredUpdateRate(still_rate)
    rmse, max_error, _ = errors_8bit(interactive_image, still_image)
    row = {"still_frame_s": still_s, "interactive_frame_s": interactive_s,
           "time_ratio": still_s / interactive_s if interactive_s > 0 else None,
           "update_rate": INTERACTIVE_RATE, "image_sample_distance": distance,
           "still_image_sample_distance": still_distance, "rmse": rmse, "max_error": max_error,
           "median_frame_s": interactive_s, "errors": len(errors)}
    mapper.ReleaseGraphicsResources(stage.window)
    stage.volume.SetMapper(None)
    return row


# The tolerance sweep (issue #19): requested error tolerances, 0 being the fixed rule.
TOLERANCES = (0.0, 1.0 / 16, 1.0 / 64, 1.0 / 255, 1.0 / 512, 1.0 / 1024)
TOLERANCE_METHODS = (("hex-quadrature-4", 4), ("hex-adaptive", None))


def measure_tolerance(stage, grid, array, prop, order, tolerance, frames, reference):
    """The camera path at one error tolerance (time, achieved error on the first view),
    then the first view again with the profile switch: (sub-)pieces integrated."""
    row = measure(stage, grid, array, prop, hexahedral(order, tolerance), frames, reference)
    camera = stage.renderer.GetActiveCamera()
    aim_camera(camera, grid.GetBounds())
    mapper, method_prop, _, _ = hexahedral(order, tolerance)(grid, array, prop)
    mapper.SetProfile(1)
    stage.volume.SetMapper(mapper)
    stage.volume.SetProperty(method_prop)
    stage.render()
    row["pieces"] = mapper.GetLastNumberOfIntegratedPieces()
    row["pieces_per_segment"] = row["pieces"] / max(mapper.GetLastNumberOfCellSegments(), 1)
    row["mapped_points"] = mapper.GetLastNumberOfMappedPoints()
    row["curved_cells"] = mapper.GetNumberOfCurvedCells()
    row["tolerance"] = tolerance
    row["tolerance_255"] = 255.0 * tolerance
    row["bound_255"] = 255.0 * tolerance + 1.0 if tolerance > 0 else None
    mapper.ReleaseGraphicsResources(stage.window)
    stage.volume.SetMapper(None)
    return row


def look_along_chords(camera, height, tilt):
    """Parallel projection along +y, tilted up by `tilt` degrees, centred on the band at
    half height: chords through the half x < 0 of the sector, some grazing its inner wall."""
    center, half_width = LONG_RAYS_BAND
    t = math.radians(tilt)
    camera.ParallelProjectionOn()
    camera.SetParallelScale(half_width)
    camera.SetFocalPoint(center, 0.0, 0.5 * height)
    camera.SetPosition(center, -3.0 * math.cos(t), 0.5 * height - 3.0 * math.sin(t))
    camera.SetViewUp(0, 0, 1)
    camera.OrthogonalizeViewUp()
    camera.SetClippingRange(1.0, 5.0)


def measure_long_rays(stage, grid, prop, make, tilt):
    """One view along the mesh's long direction: the first frame (uploads) and one more,
    the counters of the second."""
    camera = stage.renderer.GetActiveCamera()
    look_along_chords(camera, 0.5, tilt)
    errors = []
    mapper, method_prop, _, _ = make(grid, "Scalar", prop)
    watch_errors(mapper, errors)
    stage.volume.SetMapper(mapper)
    stage.volume.SetProperty(method_prop)
    first = stage.render()
    frame = stage.render()
    pixels = stage.size * stage.size
    row = {"first_frame_s": first, "median_frame_s": frame, "lost_rays": mapper.GetLastNumberOfLostRays(),
           "step_limit_hits": mapper.GetLastNumberOfStepLimitHits(),
           "rescued_steps": mapper.GetLastNumberOfRescuedSteps(),
           "truncated_pixels": mapper.GetLastNumberOfTruncatedPixels(),
           "cell_segments": mapper.GetLastNumberOfCellSegments(),
           "segments_per_pixel": mapper.GetLastNumberOfCellSegments() / pixels,
           "view": "along y, tilt %g" % tilt, "rss_mib": rss_mib(), "errors": len(errors)}
    mapper.ReleaseGraphicsResources(stage.window)
    stage.volume.SetMapper(None)
    camera.ParallelProjectionOff()
    return row


def measure_side_by_side(stage, grid, array, prop, n, frames):
    """regular-post and vtkGPUVolumeRayCastMapper on one resampled n^3 grid, at the same
    sample distance (half the smallest spacing) in the same window: each in its own
    volume, the two rendered alternately at every camera position, so that both see the
    same views and the same load on the machine. Returns one row per mapper."""
    image, prep = resample(grid, n)
    step = 0.5 * min(image.GetSpacing())
    ours = hexvolume.vtkRegularGridRayCastMapper()
    ours.SetClassificationToPost()
    theirs = vtk.vtkGPUVolumeRayCastMapper()
    theirs.AutoAdjustSampleDistancesOff()
    theirs.SetUseJittering(0)
    rng = image.GetPointData().GetArray(array).GetRange()
    entries = []
    for name, family, mapper, method_prop in (
            ("regular-post-%d" % n, "HexVolume", ours, prop),
            ("vtk-gpu-resampled-%d" % n, "VTK", theirs, image_mapper_property(prop, rng))):
        mapper.SetInputData(image)
        mapper.SetSampleDistance(step)
        select(mapper, array)
        errors = []
        watch_errors(mapper, errors)
        volume = vtk.vtkVolume()
        volume.SetMapper(mapper)
        volume.SetProperty(method_prop)
        volume.VisibilityOff()
        stage.renderer.AddVolume(volume)
        entries.append({"name": name, "family": family, "mapper": mapper, "volume": volume, "errors": errors,
                        "times": [], "row": {"prep_s": prep, "sample_distance": step}})
    stage.volume.VisibilityOff()
    camera = stage.renderer.GetActiveCamera()
    aim_camera(camera, grid.GetBounds())

    def frame(entry, grab=False):
        entry["volume"].VisibilityOn()
        t = stage.render()
        image = stage.grab() if grab else None
        entry["volume"].VisibilityOff()
        return t, image

    for entry in entries:
        entry["row"]["first_frame_s"], entry["image"] = frame(entry, grab=True)
    for _ in range(frames):
        camera.Azimuth(360.0 / frames)
        for entry in entries:
            entry["times"].append(frame(entry)[0])
    rmse, maximum, _ = errors_8bit(entries[0]["image"], entries[1]["image"])
    rows = []
    for entry in entries:
        row = entry["row"]
        row["median_frame_s"] = statistics.median(entry["times"])
        row["max_frame_s"] = max(entry["times"])
        row["fps"] = 1.0 / row["median_frame_s"]
        row["rmse_vs_vtk_gpu"], row["max_vs_vtk_gpu"] = (rmse, maximum) if entry is entries[0] else (0.0, 0.0)
        row["rss_mib"] = rss_mib()
        row["errors"] = len(entry["errors"])
        row.update({"method": entry["name"], "family": entry["family"]})
        entry["mapper"].ReleaseGraphicsResources(stage.window)
        stage.renderer.RemoveVolume(entry["volume"])
        rows.append(row)
    ours_row, theirs_row = rows
    ours_row["time_ratio"] = ours_row["median_frame_s"] / theirs_row["median_frame_s"]
    theirs_row["time_ratio"] = 1.0
    stage.volume.VisibilityOn()
    return rows


# ----------------------------------------------------------------------------
# Tables

def table_timings(grid, array, prop):
    psi = hexvolume.vtkPartialPreIntegrationTable()
    psi.Build()
    tf = hexvolume.vtkLinearizedTransferFunction()
    tf.Build(prop, 0)
    table = hexvolume.vtkPreIntegrationTable3D()
    table.SetScalarResolution(128)
    table.SetLengthResolution(128)
    table.SetScalarRange(grid.GetPointData().GetArray(array).GetRange())
    table.SetMaximumLength(prop.GetScalarOpacityUnitDistance())
    table.Build(tf, psi)
    full = table.GetLastBuildTime()
    # A transfer-function edit: the colour of the top node changes (the table changes
    # only for steps that reach the upper half of the range).
    lo, hi = grid.GetPointData().GetArray(array).GetRange()
    color = prop.GetRGBTransferFunction()
    top = [0.0] * 6
    color.GetNodeValue(color.GetSize() - 1, top)
    color.AddRGBPoint(hi, 0.8, 0.1, 0.1)
    tf.Build(prop, 0)
    updated = table.Build(tf, psi)
    incremental = table.GetLastBuildTime()
    color.AddRGBPoint(hi, top[1], top[2], top[3])
    return {"psi_size": psi.GetSize(), "psi_build_s": psi.GetLastBuildTime(),
            "table3d_entries": 128 ** 3, "table3d_full_s": full,
            "table3d_edit_s": incremental, "table3d_edit_entries": updated}


# ----------------------------------------------------------------------------
# Output

COLUMNS = ["series", "dataset", "cells", "grid", "method", "family", "size", "prep_s", "first_frame_s",
           "median_frame_s", "max_frame_s", "fps", "bytes_per_cell", "bytes_total", "rmse", "max_error", "psnr", "lost_rays",
           "cell_segments", "table_build_s", "sample_distance", "time_ratio", "rmse_vs_vtk_gpu", "max_vs_vtk_gpu",
           "rmse_difference", "rss_mib", "errors", "storage_blocks", "largest_block",
           # long-rays series
           "view", "step_limit_hits", "rescued_steps", "truncated_pixels",
           # profile series
           "passes_s", "boundary_s", "resolve_s", "composite_s", "dispatches", "crossings", "covered_pixels",
           "covered_source", "pieces", "patch_tests", "tf_reads", "psi_reads", "mapped_points", "segments_per_pixel",
           "resolve_us_per_pixel", "resolve_ns_per_segment", "pieces_per_segment", "patch_tests_per_segment",
           "tf_reads_per_segment", "psi_reads_per_segment", "mapped_points_per_segment",
           # interactive series
           "still_frame_s", "interactive_frame_s", "update_rate", "image_sample_distance",
           "still_image_sample_distance"]


def fmt(value, digits=3):
    if value == "" or value is None:
        return ""
    if isinstance(value, float):
        if math.isinf(value):
            return "inf"
        if value != 0 and (abs(value) < 1e-3 or abs(value) >= 1e5):
            return "%.*g" % (digits, value)
        return "%.*f" % (digits, value)
    return str(value)


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
        w.writeheader()
        for row in rows:
            w.writerow({k: row.get(k, "") for k in COLUMNS})


def pareto(points):
    """Indices of the points not beaten in both time and error."""
    front = []
    for i, (t, e) in enumerate(points):
        if not any((t2 <= t and e2 <= e) and (t2 < t or e2 < e) for j, (t2, e2) in enumerate(points) if j != i):
            front.append(i)
    return sorted(front, key=lambda i: points[i][0])


def plot(out, rows):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    files = []
    accuracy = [r for r in rows if r["series"] == "accuracy" and r.get("rmse", "") != ""]
    names = sorted({r["dataset"] for r in accuracy}, key=lambda n: [r["dataset"] for r in accuracy].index(n))
    if names:
        fig, axes = plt.subplots(1, len(names), figsize=(5.2 * len(names), 4.6), squeeze=False)
        for ax, name in zip(axes[0], names):
            subset = [r for r in accuracy if r["dataset"] == name]
            pts = [(r["median_frame_s"], max(r["rmse"], 1e-3)) for r in subset]
            for r, (t, e) in zip(subset, pts):
                ax.scatter(t, e, marker="o" if r["family"] == "HexVolume" else "s",
                           color="tab:blue" if r["family"] == "HexVolume" else "tab:orange")
                ax.annotate(r["method"], (t, e), fontsize=6, xytext=(3, 2), textcoords="offset points")
            front = pareto(pts)
            ax.plot([pts[i][0] for i in front], [pts[i][1] for i in front], "k--", linewidth=0.8, label="Pareto front")
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlabel("median time per frame (s)")
            ax.set_ylabel("RMSE vs reference (8-bit, /255)")
            ax.set_title("%s (%d cells, %dx%d)" % (name, subset[0]["cells"], subset[0]["size"], subset[0]["size"]))
            ax.grid(True, which="both", linewidth=0.3)
            ax.legend(fontsize=7, loc="upper right")
        fig.tight_layout()
        path = os.path.join(out, "error_vs_time.png")
        fig.savefig(path, dpi=110)
        plt.close(fig)
        files.append(path)
    sweep = [r for r in rows if r["series"] == "tolerance" and r["tolerance"] > 0]
    sweep_names = sorted({r["dataset"] for r in sweep}, key=lambda n: [r["dataset"] for r in sweep].index(n))
    if sweep_names:
        fig, axes = plt.subplots(2, len(sweep_names), figsize=(4.6 * len(sweep_names), 7.4), squeeze=False)
        for column, name in enumerate(sweep_names):
            top, bottom = axes[0][column], axes[1][column]
            for index, method in enumerate(m for m, _ in TOLERANCE_METHODS):
                rs = sorted([r for r in sweep if r["dataset"] == name and r["method"] == method],
                            key=lambda r: r["tolerance"])
                if not rs:
                    continue
                colour = "C%d" % index
                xs = [r["tolerance_255"] for r in rs]
                top.plot(xs, [max(r["max_error"], 0.1) for r in rs], "o-", color=colour, label=method + " max")
                top.plot(xs, [max(r["rmse"], 0.01) for r in rs], "s:", color=colour, label=method + " RMSE")
                bottom.plot(xs, [r["median_frame_s"] for r in rs], "o-", color=colour, label=method)
                fixed = [r for r in rows if r["series"] == "tolerance" and r["dataset"] == name
                         and r["method"] == method and r["tolerance"] == 0]
                if fixed:
                    bottom.axhline(fixed[0]["median_frame_s"], color=colour, linestyle="--", linewidth=0.8,
                                   label=method + ", tolerance 0")
            xs = sorted({r["tolerance_255"] for r in sweep if r["dataset"] == name})
            top.plot(xs, [x + 1.0 for x in xs], "k--", linewidth=0.8, label="requested + 1/255 (8-bit)")
            for ax in (top, bottom):
                ax.set_xscale("log")
                ax.set_xlabel("requested tolerance (/255)")
                ax.grid(True, which="both", linewidth=0.3)
                ax.legend(fontsize=6)
            top.set_yscale("log")
            top.set_ylabel("achieved error vs reference (/255)")
            bottom.set_ylabel("median time per frame (s)")
            size = [r for r in sweep if r["dataset"] == name][0]["size"]
            top.set_title("%s, %dx%d" % (name, size, size))
        fig.tight_layout()
        path = os.path.join(out, "tolerance_sweep.png")
        fig.savefig(path, dpi=110)
        plt.close(fig)
        files.append(path)
    for series, key, xlabel in (("cells", "cells", "cells"), ("image", "size", "image size (pixels per side)")):
        subset = [r for r in rows if r["series"] == "scaling-" + series]
        if not subset:
            continue
        fig, axes = plt.subplots(1, 2, figsize=(10.4, 4.2))
        for index, method in enumerate(sorted({r["method"] for r in subset})):
            colour = "C%d" % index  # one colour per method in both panels
            rs = sorted([r for r in subset if r["method"] == method], key=lambda r: r[key])
            axes[0].plot([r[key] for r in rs], [r["median_frame_s"] for r in rs], "o-", color=colour, label=method)
            with_bytes = [r for r in rs if r.get("bytes_total", "") != ""]
            if with_bytes:
                axes[1].plot([r[key] for r in with_bytes], [r["bytes_total"] / 2 ** 20 for r in with_bytes], "o-",
                             color=colour, label=method + " (GPU data)")
            axes[1].plot([r[key] for r in rs], [r["rss_mib"] for r in rs], ":", color=colour,
                         label=method + " (process RSS)")
        for ax, ylabel in zip(axes, ("median time per frame (s)", "memory (MiB)")):
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlabel(xlabel)
            ax.set_ylabel(ylabel)
            ax.grid(True, which="both", linewidth=0.3)
            ax.legend(fontsize=7)
        fig.tight_layout()
        path = os.path.join(out, "scaling_%s.png" % series)
        fig.savefig(path, dpi=110)
        plt.close(fig)
        files.append(path)
    return files


def find(rows, dataset, method, series="accuracy"):
    for r in rows:
        if r["series"] == series and r["dataset"] == dataset and r["method"] == method:
            return r
    return None


def targets(rows, tables):
    """The issue's targets as ratios from this run (met or missed, with the numbers)."""
    lines = []

    def verdict(ok):
        return "met" if ok else "**missed**"

    for dataset in sorted({r["dataset"] for r in rows if r["series"] == "accuracy"}):
        pt = find(rows, dataset, "vtk-projected-tetrahedra")
        ad = find(rows, dataset, "hex-adaptive")
        q4 = find(rows, dataset, "hex-quadrature-4")
        if not (pt and ad and q4):
            continue
        speed = pt["median_frame_s"] / ad["median_frame_s"]
        accuracy = pt["rmse"] / max(ad["rmse"], 1e-9)
        lines.append("- %s at %dx%d: adaptive linear runs at %.2fx the frame rate of vtkProjectedTetrahedraMapper "
                     "(target >= 3x: %s) with %.1fx lower RMSE (%.2f vs %.2f /255; target >= 10x: %s)."
                     % (dataset, pt["size"], pt["size"], speed, verdict(speed >= 3), accuracy, ad["rmse"], pt["rmse"], verdict(accuracy >= 10)))
        ratio = q4["median_frame_s"] / pt["median_frame_s"]
        lines.append("- %s: quadrature order 4 takes %.2fx the time per frame of vtkProjectedTetrahedraMapper "
                     "(target <= 1: %s)." % (dataset, ratio, verdict(ratio <= 1.0)))
    per_cell = [r for r in rows if r["series"] == "accuracy" and r["method"] == "hex-quadrature-4"]
    for r in per_cell:
        t5 = find(rows, r["dataset"], "tet5")
        lines.append("- %s: %.1f bytes per hexahedron uploaded (target <= 80: %s); the 5-tetrahedra path: %.1f."
                     % (r["dataset"], r["bytes_per_cell"], verdict(r["bytes_per_cell"] <= 80),
                        t5["bytes_per_cell"] if t5 else float("nan")))
    cells = sorted([r for r in rows if r["series"] == "scaling-cells" and r["method"] == "hex-adaptive"],
                   key=lambda r: r["cells"])
    if len(cells) >= 3:
        big = cells[-1]
        lines.append("- %d cells rendered at %dx%d without running out of memory: %s (%d render errors, %.0f MiB "
                     "GPU data, %.0f MiB process); %d of the frame's rays lost their way."
                     % (big["cells"], big["size"], big["size"], verdict(big["errors"] == 0), big["errors"],
                        big["bytes_total"] / 2 ** 20, big["rss_mib"], big["lost_rays"]))
        # Time against the work (cell segments integrated), above the fixed per-frame cost:
        # the slope of log(time) against log(segments) over the larger meshes.
        tail = cells[1:]
        xs = [math.log(r["cell_segments"]) for r in tail]
        ys = [math.log(r["median_frame_s"]) for r in tail]
        slope = np.polyfit(xs, ys, 1)[0]
        lines.append("- time per frame against cell segments crossed (%d to %d cells): log-log slope %.2f "
                     "(target <= 1, linear; allowed 1.1 for noise: %s)."
                     % (tail[0]["cells"], tail[-1]["cells"], slope, verdict(slope <= 1.1)))
    for r in rows:
        if r["series"] == "gpu-match" and r["family"] == "HexVolume":
            lines.append("- %s, one %s grid, %dx%d, sample distance %.4g for both: %s takes %.2fx the time per frame "
                         "of vtkGPUVolumeRayCastMapper (target <= 1.2: %s); images %.2f/255 RMSE apart."
                         % (r["dataset"], r["grid"], r["size"], r["size"], r["sample_distance"], r["method"],
                            r["time_ratio"], verdict(r["time_ratio"] <= 1.2), r["rmse_vs_vtk_gpu"]))
    cli = [r for r in rows if r["series"] == "cli-match" and not r["errors"]]
    if cli:
        worst = max(abs(r["rmse_difference"]) for r in cli)
        ratios = [r["time_ratio"] for r in cli]
        lines.append("- %s: hexvolume-render's VTK-mapper methods (%s) against the benchmark's rows: RMSE within "
                     "%.3f/255 of theirs (target <= 0.05: %s), time per frame %.2f-%.2fx theirs (same run)."
                     % (cli[0]["dataset"], ", ".join(r["method"] for r in cli), worst, verdict(worst <= 0.05),
                        min(ratios), max(ratios)))
    sweep = [r for r in rows if r["series"] == "tolerance"]
    controlled = [r for r in sweep if r["tolerance"] > 0]
    if controlled:
        worst = max(controlled, key=lambda r: r["max_error"] - r["bound_255"])
        lines.append("- tolerance sweep: achieved max error within tolerance + 1/255 in every row (%d rows; worst "
                     "%s %s at %.3g/255: max %.0f/255): %s."
                     % (len(controlled), worst["dataset"], worst["method"], worst["tolerance_255"],
                        worst["max_error"], verdict(all(r["max_error"] <= r["bound_255"] for r in controlled))))
        for dataset in sorted({r["dataset"] for r in controlled}):
            for method, _ in TOLERANCE_METHODS:
                pick = {round(r["tolerance"] * 1024): r for r in sweep if r["dataset"] == dataset
                        and r["method"] == method}
                loose, tight, fixed, default = pick.get(64), pick.get(1), pick.get(0), pick.get(2)
                if not (loose and tight):
                    continue
                lines.append("- %s %s: from 1/1024 to 1/16, pieces %d -> %d and time per frame %.3f -> %.3f s "
                             "(looser costs less: %s)"
                             % (dataset, method, tight["pieces"], loose["pieces"], tight["median_frame_s"],
                                loose["median_frame_s"], verdict(loose["pieces"] < tight["pieces"]
                                                                 and loose["median_frame_s"] < tight["median_frame_s"]))
                             + ("; 1/512 takes %.2fx the time of tolerance 0 (%d of %d cells curved)."
                                % (default["median_frame_s"] / fixed["median_frame_s"], default["curved_cells"],
                                   default["cells"]) if fixed and default else "."))
    if tables:
        lines.append("- 3D pre-integration table, %d entries: full build %.2f s (target < 1 s: %s), after a "
                     "transfer-function edit %.2f s (%d entries recomputed); psi table %dx%d: %.2f s."
                     % (tables["table3d_entries"], tables["table3d_full_s"], verdict(tables["table3d_full_s"] < 1.0),
                        tables["table3d_edit_s"], tables["table3d_edit_entries"], tables["psi_size"],
                        tables["psi_size"], tables["psi_build_s"]))
    return lines


def pivot_table(rows):
    """Median time per frame and RMSE, one row per method, one column per dataset."""
    accuracy = [r for r in rows if r["series"] == "accuracy"]
    names = []
    for r in accuracy:
        if r["dataset"] not in names:
            names.append(r["dataset"])
    if not names:
        return []
    methods = []
    for r in accuracy:
        if r["method"] not in methods:
            methods.append(r["method"])
    out = ["### Time per frame and RMSE (/255) at a glance", "",
           "| method | " + " | ".join("%s (%d cells)" % (n, find(rows, n, accuracy[0]["method"])["cells"])
                                      for n in names) + " |",
           "|---|" + "---|" * len(names)]
    for m in methods:
        cells = []
        for n in names:
            r = find(rows, n, m)
            cells.append("%.3g s, %.2f" % (r["median_frame_s"], r["rmse"]) if r else "")
        out.append("| %s | %s |" % (m, " | ".join(cells)))
    return out + [""]


def write_markdown(path, rows, tables, header, target_lines, plots):
    out = [header, ""]
    out.append("Errors: 8-bit RGB over black, all pixels and channels, first frame of the path, "
               "against vtkHexahedralReferenceRenderer; /255. Times: wall clock of Render() + glFinish.")
    out.append("")
    if target_lines:
        out += ["### Targets", ""] + target_lines + [""]
    out += pivot_table(rows)
    for series, title in (("accuracy", "Speed and accuracy"),
                          ("gpu-match", "One grid, one sample distance: regular-post and vtkGPUVolumeRayCastMapper"),
                          ("cli-match", "hexvolume-render's VTK-mapper methods against the rows above"),
                          ("scaling-cells", "Scaling with cells"), ("scaling-image", "Scaling with image size"),
                          ("profile", "Profile: where a frame's time goes"),
                          ("long-rays", "Long rays: the 10^6- and 2*10^6-cell meshes along their long direction"),
                          ("tolerance", "Tolerance sweep: time per frame against achieved error"),
                          ("largest", "The largest mesh: arrays split over storage blocks")):
        subset = [r for r in rows if r["series"] == series]
        if not subset:
            continue
        out += ["### " + title, ""]
        cols = ["dataset", "cells", "method", "size", "prep_s", "first_frame_s", "median_frame_s", "max_frame_s",
                "bytes_per_cell", "rmse", "max_error", "psnr"]
        if series == "gpu-match":
            out += ["Rendered alternately at every camera position; time_ratio: median time per frame over "
                    "vtkGPUVolumeRayCastMapper's; rmse_vs_vtk_gpu: first frames against each other (/255).", ""]
            cols = ["dataset", "grid", "method", "size", "sample_distance", "first_frame_s", "median_frame_s",
                    "max_frame_s", "time_ratio", "rmse_vs_vtk_gpu", "max_vs_vtk_gpu", "errors"]
        elif series == "cli-match":
            out += ["`hexvolume-render FILE --method M --size S --frames N --camera-path --compare-reference "
                    "--tolerance 1e-5 --json`, run after the accuracy rows; time_ratio: its median time per frame "
                    "over the row's; rmse_difference: its RMSE minus the row's (/255).", ""]
            cols = ["dataset", "method", "size", "first_frame_s", "median_frame_s", "time_ratio", "rmse",
                    "max_error", "rmse_difference", "errors"]
        elif series == "largest":
            out += ["The built-in mesh at R x 4R x R cells (--largest-resolution), two frames of the camera path; "
                    "bytes_total: mesh data on the GPU, in storage_blocks blocks of at most largest_block bytes; "
                    "first_frame_s includes the upload and the shader compile; rss_mib: the process's resident memory after the frames.", ""]
            cols = ["dataset", "grid", "cells", "method", "size", "first_frame_s", "median_frame_s", "max_frame_s",
                    "bytes_per_cell", "bytes_total", "storage_blocks", "largest_block", "lost_rays", "rss_mib",
                    "errors"]
        elif series == "profile":
            out += ["Profile switch on (vtkMeshRayCastMapper::SetProfile), median over the camera path after the "
                    "first frame. Pass times: GPU seconds (GL_TIME_ELAPSED), boundary = crossing lists, resolve = "
                    "all compute dispatches (hexahedra) or the fragment resolve (tetrahedra, which composites as it "
                    "goes: no composite pass), composite = the draw of the finished rays; median_frame_s: wall "
                    "time per frame with the queries' stall. Per segment: pieces integrated, ray/patch tests, "
                    "floats read from the transfer-function nodes (tf) and the psi table (psi); the walk also "
                    "loads one cell per segment (8 ids, 24 point coordinates, 8 point scalars, 1 neighbour), not "
                    "counted. px: pixels whose ray crosses the mesh boundary, or where marked `lit` (the "
                    "tetrahedral resolve counts none), the non-black pixels of each frame (fewer: a ray through "
                    "transparent cells is black). The tetrahedral "
                    "resolve counts no pieces, patch tests or reads (empty).", ""]
            cols = ["dataset", "method", "size", "median_frame_s", "boundary_s", "resolve_s", "composite_s",
                    "dispatches", "covered_pixels", "covered_source", "cell_segments", "segments_per_pixel",
                    "resolve_us_per_pixel", "resolve_ns_per_segment", "pieces_per_segment", "patch_tests_per_segment",
                    "tf_reads_per_segment", "psi_reads_per_segment", "errors"]
        elif series == "long-rays":
            out += ["Parallel projection along +y through the band 0.45 <= |x| <= 0.75 of the sector (chords "
                    "of 140-280 cells, some grazing the inner wall), level and tilted by 10 degrees; counters and "
                    "time of the second frame.", ""]
            cols = ["dataset", "cells", "method", "size", "view", "first_frame_s", "median_frame_s", "lost_rays",
                    "step_limit_hits", "rescued_steps", "truncated_pixels", "cell_segments", "segments_per_pixel", "errors"]
        elif series == "tolerance":
            out += ["vtkHexahedralRayCastMapper::SetErrorTolerance (docs/error-control.md): tolerance_255 is the "
                    "requested error per pixel and channel (/255; 0: the fixed rule and whole chords), bound_255 "
                    "what the 8-bit comparison may show (requested + 1/255 of rounding); pieces: (sub-)pieces "
                    "integrated in the first view (profile switch), mapped_points: ray points mapped back into "
                    "curved cells by Newton there, curved_cells: cells marked for the true parametric path.", ""]
            cols = ["dataset", "cells", "method", "size", "tolerance_255", "median_frame_s", "rmse", "max_error",
                    "bound_255", "pieces", "pieces_per_segment", "mapped_points", "curved_cells", "errors"]
        elif series != "accuracy":
            cols = ["dataset", "cells", "method", "size", "first_frame_s", "median_frame_s", "cell_segments",
                    "bytes_total", "rss_mib", "errors"]
        out.append("| " + " | ".join(cols) + " |")
        out.append("|" + "---|" * len(cols))
        for r in subset:
            out.append("| " + " | ".join(fmt(r.get(c, "")) for c in cols) + " |")
        out.append("")
    if tables:
        out += ["### Tables", "", "| " + " | ".join(tables) + " |", "|" + "---|" * len(tables),
                "| " + " | ".join(fmt(v) for v in tables.values()) + " |", ""]
    for p in plots:
        out.append("![%s](%s)" % (os.path.basename(p), os.path.basename(p)))
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def git_commit():
    try:
        commit = subprocess.run(["git", "-C", REPO, "rev-parse", "--short", "HEAD"], capture_output=True,
                                text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", REPO, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True).stdout.strip()
        return commit + ("+changes" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


# ----------------------------------------------------------------------------

def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--quick", action="store_true", help="a few minutes: two datasets, 256x256, short series")
    mode.add_argument("--smoke", action="store_true", help="seconds: the built-in mesh, a few methods (ctest)")
    parser.add_argument("--output", help="output folder (default bench/, bench/quick, bench/smoke)")
    parser.add_argument("--data", default=os.environ.get("HEXVOLUME_DATA_DIR", os.path.join(REPO, "..", "shared", "data")))
    parser.add_argument("--size", type=int, help="image size for the accuracy series (default 512; quick 256)")
    parser.add_argument("--methods", help="comma-separated subset of method names")
    parser.add_argument("--error-tolerance", type=float,
                        help="the hexahedral methods' error tolerance where a series does not set one "
                             "(default: the mapper's, 1/512; 0: the fixed rule, as before issue #19)")
    parser.add_argument("--datasets", help="comma-separated subset of builtin,bluntfin,disk_out_ref,office")
    parser.add_argument("--series", default="accuracy,gpu-match,cli-match,scaling,long-rays,tolerance",
                        help="comma-separated subset of accuracy,gpu-match,cli-match,scaling,long-rays,tolerance,"
                             "profile,interactive,largest (default: all but profile, interactive and largest)")
    parser.add_argument("--largest-resolution", type=int, default=136,
                        help="the largest series' mesh: the built-in mesh at R x 4R x R cells (default 136: "
                             "1.006e7 cells)")
    parser.add_argument("--profile", action="store_true",
                        help="add the profile series: per-pass GPU times and work counters of the mesh methods "
                             "(%s unless --methods chooses; smoke: always)" % ", ".join(PROFILE_METHODS))
    parser.add_argument("--match-dataset", default="bluntfin",
                        help="dataset of the gpu-match series (default bluntfin)")
    parser.add_argument("--cli-dataset", default="disk_out_ref",
                        help="dataset of the cli-match series, one of the accuracy series' (default disk_out_ref)")
    args = parser.parse_args()
    global SERIES_TOLERANCE
    SERIES_TOLERANCE = args.error_tolerance

    if args.smoke:
        names, size, frames = ["builtin"], 64, 2
        cell_series, image_series, regular_sizes, gpu_size = [6], [], [32], 32
        long_ray_series = []
        keep = {"hex-quadrature-4", "hex-adaptive", "tet5", "regular-preint-32", "vtk-projected-tetrahedra"}
    elif args.quick:
        names, size, frames = ["builtin", "disk_out_ref"], 256, 4
        cell_series, image_series, regular_sizes, gpu_size = [6, 14, 29], [128, 256], [64, 128], 128
        long_ray_series = [63]
        keep = None
    else:
        names, size, frames = ["builtin", "bluntfin", "disk_out_ref", "office"], 512, 8
        cell_series, image_series, regular_sizes, gpu_size = [6, 14, 29, 63], [128, 256, 512, 1024], [64, 128], 128
        long_ray_series = [63, 80]
        keep = None
    size = args.size or size
    args.output = args.output or os.path.join(REPO, "bench", "smoke" if args.smoke else "quick" if args.quick else "")
    if args.datasets:
        names = args.datasets.split(",")
    all_methods = methods(regular_sizes, gpu_size)
    if args.methods:
        keep = set(args.methods.split(","))
        unknown = keep - {m[0] for m in all_methods}
        if unknown:
            sys.exit("hexvolume_bench: unknown methods: " + ", ".join(sorted(unknown)))
    chosen = [m for m in all_methods if keep is None or m[0] in keep]
    os.makedirs(args.output, exist_ok=True)

    series = set(args.series.split(","))
    unknown = series - {"accuracy", "gpu-match", "cli-match", "scaling", "long-rays", "tolerance", "profile",
                        "interactive", "largest"}
    if unknown:
        sys.exit("hexvolume_bench: unknown series: " + ", ".join(sorted(unknown)))
    if args.profile or args.smoke:
        series.add("profile")
    profile_names = names if "profile" in series else []
    tolerance_names = names if "tolerance" in series else []
    profiled = [m for m in chosen if is_mesh_row(m[0]) and (args.methods or m[0] in PROFILE_METHODS)]
    if "accuracy" not in series:
        names = []
    if "scaling" not in series:
        cell_series, image_series = [], []
    if "long-rays" not in series:
        long_ray_series = []
    # The acceptance grid of the regular methods: 128^3, as vtkGPUVolumeRayCastMapper's rows.
    match_size = 128
    match_names = {"regular-post-%d" % match_size, "vtk-gpu-resampled-%d" % match_size}
    run_match = "gpu-match" in series and not args.smoke and (keep is None or match_names <= keep)

    stage = Stage(size)
    rows = []
    references = {}  # the accuracy series' reference images, by dataset (the tolerance sweep's too)
    tables = None
    started = time.perf_counter()
    if run_match:
        for name, grid, array in datasets(args.data, [args.match_dataset]):
            prop = volume_property(grid, array)
            for row in measure_side_by_side(stage, grid, array, prop, match_size, max(2 * frames, 8)):
                row.update({"series": "gpu-match", "dataset": name, "cells": grid.GetNumberOfCells(),
                            "grid": "%d^3" % match_size, "size": size})
                rows.append(row)
                print("  %-26s first %7.3f s  median %7.3f s  ratio %5.2f" % (
                    row["method"], row["first_frame_s"], row["median_frame_s"], row["time_ratio"]), flush=True)
    for name, grid, array in datasets(args.data, names):
        prop = volume_property(grid, array)
        camera = stage.renderer.GetActiveCamera()
        aim_camera(camera, grid.GetBounds())
        reference, reference_time = reference_image(grid, array, prop, camera, size, 1e-5)
        references[name] = reference
        print("%s: %d cells, reference %dx%d in %.2f s" % (name, grid.GetNumberOfCells(), size, size, reference_time),
              flush=True)
        if tables is None:
            tables = table_timings(grid, array, prop)
        for method, family, make in chosen:
            row = measure(stage, grid, array, prop, make, frames, reference)
            row.update({"series": "accuracy", "dataset": name, "cells": grid.GetNumberOfCells(), "method": method,
                        "family": family, "size": size})
            rows.append(row)
            print("  %-26s first %7.3f s  median %7.3f s  RMSE %6.2f /255  max %5.0f" % (
                method, row["first_frame_s"], row["median_frame_s"], row["rmse"], row["max_error"]), flush=True)

    for name, grid, array in datasets(args.data, profile_names):
        prop = volume_property(grid, array)
        for method, family, make in profiled:
            row = measure_profile(stage, grid, array, prop, make, frames)
            row.update({"series": "profile", "dataset": name, "cells": grid.GetNumberOfCells(), "method": method,
                        "family": family, "size": size})
            rows.append(row)
            print("  profile %-18s %s: boundary %6.3f  resolve %6.3f  composite %6.4f s  %3d dispatches  "
                  "%s segments/px  %s pieces/segment  %s patch tests/segment" % (
                      method, name, row["boundary_s"], row["resolve_s"], row["composite_s"], row["dispatches"],
                      fmt(row["segments_per_pixel"], 1) or "-", fmt(row["pieces_per_segment"], 2) or "-",
                      fmt(row["patch_tests_per_segment"], 1) or "-"), flush=True)

    tolerance_methods = [(m, order) for m, order in TOLERANCE_METHODS if keep is None or m in keep]
    for name, grid, array in datasets(args.data, tolerance_names):
        # Same size, view and optical model as the accuracy series, one dataset at a time.
        prop = volume_property(grid, array)
        reference = references.get(name)
        if reference is None:
            camera = stage.renderer.GetActiveCamera()
            aim_camera(camera, grid.GetBounds())
            reference, _ = reference_image(grid, array, prop, camera, size, 1e-5)
        for method, order in tolerance_methods:
            for tolerance in (TOLERANCES if not args.smoke else (0.0, 1.0 / 16, 1.0 / 512, 1.0 / 1024)):
                row = measure_tolerance(stage, grid, array, prop, order, tolerance, frames, reference)
                row.update({"series": "tolerance", "dataset": name, "cells": grid.GetNumberOfCells(),
                            "method": method, "family": "HexVolume", "size": size})
                rows.append(row)
                print("  tolerance %-16s %s %7.3g/255: median %7.3f s  max %4.0f  RMSE %6.3f /255  %d pieces  "
                      "%d curved cells" % (method, name, row["tolerance_255"], row["median_frame_s"],
                                           row["max_error"], row["rmse"], row["pieces"], row["curved_cells"]),
                      flush=True)

    if "cli-match" in series and not args.smoke:
        for name, grid, array in datasets(args.data, [n for n in names if n == args.cli_dataset]):
            rows += measure_cli(rows, args.data, name, array, frames)

    scaling_methods = [m for m in all_methods if m[0] in ("hex-adaptive", "hex-quadrature-4", "vtk-projected-tetrahedra")
                       and (keep is None or m[0] in keep)]
    scaling_size = 512 if not (args.quick or args.smoke) else size
    stage.resize(scaling_size)
    for r in cell_series:
        grid = test_mesh((r, 4 * r, r))
        prop = volume_property(test_mesh(), "Scalar")  # one optical model for the whole series
        for method, family, make in scaling_methods:
            if family == "VTK" and grid.GetNumberOfCells() > 200000:
                continue  # vtkProjectedTetrahedraMapper's sort of 5 million tetrahedra per frame: not measured
            row = measure(stage, grid, "Scalar", prop, make, max(frames // 2, 2))
            row.update({"series": "scaling-cells", "dataset": "builtin", "cells": grid.GetNumberOfCells(),
                        "method": method, "family": family, "size": scaling_size})
            rows.append(row)
            print("  scaling %-20s %8d cells  median %7.3f s" % (method, row["cells"], row["median_frame_s"]), flush=True)
    if image_series:
        grid = test_mesh((14, 56, 14))
        prop = volume_property(test_mesh(), "Scalar")
        for s in image_series:
            stage.resize(s)
            for method, family, make in scaling_methods:
                row = measure(stage, grid, "Scalar", prop, make, max(frames // 2, 2))
                row.update({"series": "scaling-image", "dataset": "builtin", "cells": grid.GetNumberOfCells(),
                            "method": method, "family": family, "size": s})
                rows.append(row)
                print("  image %-22s %5d px  median %7.3f s" % (method, s, row["median_frame_s"]), flush=True)

    long_ray_methods = [m for m in all_methods if m[0] in ("hex-quadrature-4", "hex-adaptive")
                        and (keep is None or m[0] in keep)]
    if long_ray_series and long_ray_methods:
        stage.resize(LONG_RAYS_SIZE)
    for r in long_ray_series:
        grid = test_mesh((r, 4 * r, r))
        prop = volume_property(test_mesh(), "Scalar")  # the scaling series' optical model
        for method, family, make in long_ray_methods:
            for tilt in LONG_RAYS_TILTS:
                row = measure_long_rays(stage, grid, prop, make, tilt)
                row.update({"series": "long-rays", "dataset": "builtin", "cells": grid.GetNumberOfCells(),
                            "grid": "%dx%dx%d" % (r, 4 * r, r), "method": method, "family": family,
                            "size": LONG_RAYS_SIZE})
                rows.append(row)
                print("  long rays %-16s %8d cells  %-16s lost %d  step limit %d  truncated %d  %.0f segments/pixel"
                      "  %.2f s" % (method, row["cells"], row["view"], row["lost_rays"], row["step_limit_hits"],
                                    row["truncated_pixels"], row["segments_per_pixel"], row["median_frame_s"]),
                      flush=True)

    if "largest" in series:
        # The largest mesh this machine renders (issue 18): the built-in mesh at
        # (R, 4R, R), whose arrays pass llvmpipe's 128 MiB storage-block limit and are
        # split over several blocks; two frames of the camera path each.
        r = args.largest_resolution
        stage.resize(LARGEST_SIZE)
        grid = test_mesh((r, 4 * r, r))
        prop = volume_property(test_mesh(), "Scalar")
        for method, family, make in [m for m in all_methods if m[0] in ("hex-adaptive", "hex-quadrature-4")
                                     and (keep is None or m[0] in keep)]:
            row = measure(stage, grid, "Scalar", prop, make, 2)
            row.update({"series": "largest", "dataset": "builtin", "cells": grid.GetNumberOfCells(),
                        "grid": "%dx%dx%d" % (r, 4 * r, r), "method": method, "family": family,
                        "size": LARGEST_SIZE})
            rows.append(row)
            print("  largest %-16s %9d cells  %.0f MiB on the GPU in %d storage blocks (largest %.0f MiB)  "
                  "first frame %.1f s, median %.1f s, RSS %.0f MiB, lost rays %d, errors %d" % (
                      method, row["cells"], row["bytes_total"] / 2 ** 20, row["storage_blocks"],
                      row["largest_block"] / 2 ** 20, row["first_frame_s"], row["median_frame_s"], row["rss_mib"],
                      row["lost_rays"], row["errors"]), flush=True)
        del grid

    if "interactive" in series:
        # Still against interactive frames (issue #16): bluntfin at 512x512 (smoke: the
        # built-in mesh at its size), the hexahedral methods.
        stage.resize(size if args.smoke else 512)
        interactive_methods = [m for m in all_methods if m[0] in ("hex-adaptive", "hex-quadrature-4")
                               and (keep is None or m[0] in keep)]
        for name, grid, array in datasets(args.data, ["builtin"] if args.smoke else ["bluntfin"]):
            prop = volume_property(grid, array)
            for method, family, make in interactive_methods:
                row = measure_interactive(stage, grid, array, prop, make, frames)
                row.update({"series": "interactive", "dataset": name, "cells": grid.GetNumberOfCells(),
                            "method": method, "family": family, "size": stage.size})
                rows.append(row)
                print("  interactive %-16s %s %dx%d: still %7.3f s  interactive %7.3f s (%.0f fps asked, distance %d)"
                      "  ratio %5.2f  RMSE %6.2f /255" % (
                          method, name, stage.size, stage.size, row["still_frame_s"], row["interactive_frame_s"],
                          INTERACTIVE_RATE, row["image_sample_distance"], row["time_ratio"] or 0.0, row["rmse"]),
                      flush=True)

    command = "scripts/bench " + " ".join(sys.argv[1:])
    header = ("Benchmark: `%s` at commit %s, %s, OpenGL renderer: %s, %d CPU cores, %.0f s; the hexahedral "
              "methods at error tolerance %.6g/255 where a series does not set one."
              % (command.strip(), git_commit(), time.strftime("%Y-%m-%d"), stage.renderer_string(),
                 os.cpu_count() or 0, time.perf_counter() - started,
                 255.0 * (SERIES_TOLERANCE if SERIES_TOLERANCE is not None
                          else hexvolume.vtkHexahedralRayCastMapper().GetErrorTolerance())))
    write_csv(os.path.join(args.output, "results.csv"), rows)
    plots = plot(args.output, rows)
    target_lines = targets(rows, tables)
    write_markdown(os.path.join(args.output, "results.md"), rows, tables, header, target_lines, plots)
    print(header)
    for line in target_lines:
        print(line)
    print("wrote %s" % os.path.join(args.output, "results.md"))
    failures = (sum(r["errors"] for r in rows) + sum(r.get("lost_rays", 0) or 0 for r in rows)
                + sum(r.get("step_limit_hits", 0) or 0 for r in rows))
    if args.smoke:
        # The smoke test's bound: the hexahedral methods match the reference.
        for r in rows:
            if r["method"].startswith("hex-") and r.get("rmse", 0) > 2.0:
                print("FAIL: %s RMSE %.2f /255 > 2" % (r["method"], r["rmse"]))
                failures += 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
