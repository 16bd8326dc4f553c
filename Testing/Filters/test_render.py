"""Renders DeformableMedialMesh on Data/bending-tube at the last time step
(pvpython under xvfb): on the left the Surface Error output coloured by
RelativeReconstructionError with a colour bar, on the right the envelope of
the fitted medial mesh (MedialMeshEnvelope of output 0, translucent, with the
medial mesh inside as lines), in a two-view layout saved as a 1200x600 PNG.
The PNG is read back and checked: its size, that it is not blank, and that
the Cool to Warm colour map shows on the surface itself (blue and red pixels
outside the colour bar). The PNG is made in a temp dir and copied to
$DMAT_BINARY_DIR/Testing/render_surface_error.png for humans."""
import os
import shutil
import sys
import tempfile
import time

import paraview.simple as simple
from paraview.simple import *  # noqa: F401,F403  (the plugin comes through PV_PLUGIN_PATH)
from paraview import servermanager as sm
from vtkmodules.vtkIOImage import vtkPNGReader

import dmat_testing as t

WIDTH, HEIGHT = 1200, 600
BAR_ROWS = 0.25  # the colour bar (and its title) lies in the bottom 25% of the left view


def classify(r, g, b):
    """'blue' / 'red' for the two ends of Cool to Warm (shaded), else None."""
    if b > r + 50 and b > g + 25:
        return "blue"
    if r > g + 60 and r > b + 50:
        return "red"
    return None


def main():
    start = time.time()
    frames = t.tube_frames()
    reader = TriangleOBJSeriesReader(FileNames=frames)
    medial = MedialMeshReader(FileNames=[t.tube_reference()])
    fit = DeformableMedialMesh(Input=reader, ReferenceMedialMesh=medial)
    steps = list(reader.TimestepValues)
    last = steps[-1]
    scene = GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    scene.AnimationTime = last

    layout = CreateLayout("dmat render test")
    left = CreateView("RenderView")
    AssignViewToLayout(view=left, layout=layout, hint=0)
    layout.SplitHorizontal(0, 0.5)
    right = CreateView("RenderView")
    AssignViewToLayout(view=right, layout=layout, hint=2)
    for view in (left, right):
        view.OrientationAxesVisibility = 0
        view.UseColorPaletteForBackground = 0
        view.Background = [1.0, 1.0, 1.0]
        view.ViewTime = last

    # Left: the surface at the last time step, coloured by its relative error.
    surface = Show(OutputPort(fit, 1), left)
    ColorBy(surface, ("POINTS", "RelativeReconstructionError"))
    surface.RescaleTransferFunctionToDataRange(True, False)
    surface.SetScalarBarVisibility(left, True)
    lut = GetColorTransferFunction("RelativeReconstructionError")
    bar = GetScalarBar(lut, left)
    bar.Title = "Relative error"
    bar.ComponentTitle = ""
    bar.Orientation = "Horizontal"
    bar.WindowLocation = "Lower Center"
    bar.ScalarBarLength = 0.6
    bar.TitleColor = bar.LabelColor = [0.0, 0.0, 0.0]
    bar.RangeLabelFormat = "%-#.2e"

    # Right: the envelope of the fitted medial mesh, or the mesh itself.
    envelope_proxy = getattr(simple, "MedialMeshEnvelope", None)
    mesh = Show(OutputPort(fit, 0), right)
    ColorBy(mesh, None)
    mesh.SetRepresentationType("Wireframe")
    mesh.AmbientColor = mesh.DiffuseColor = [0.1, 0.1, 0.1]
    mesh.LineWidth = 4.0
    mesh.RenderLinesAsTubes = 1
    if envelope_proxy is not None:
        envelope = envelope_proxy(Input=OutputPort(fit, 0))
        shown = Show(envelope, right)
        ColorBy(shown, None)
        shown.DiffuseColor = [0.55, 0.6, 0.65]
        shown.Opacity = 0.45
        print("right view: MedialMeshEnvelope of the fitted medial mesh (translucent), mesh inside")
    else:
        mesh.SetRepresentationType("Points")
        mesh.PointSize = 12.0
        mesh.RenderPointsAsSpheres = 1
        print("NOTE: the MedialMeshEnvelope proxy is not available: the right view shows the "
              "fitted medial mesh (output 0) as points instead")
    left.ResetCamera()
    # Room below the surface for the colour bar.
    camera = left.GetActiveCamera()
    position, focal = list(camera.GetPosition()), list(camera.GetFocalPoint())
    view_up = camera.GetViewUp()
    shift = 0.07 * camera.GetDistance()
    camera.SetPosition(*[p - shift * u for p, u in zip(position, view_up)])
    camera.SetFocalPoint(*[f - shift * u for f, u in zip(focal, view_up)])
    right.CameraPosition = left.CameraPosition
    right.CameraFocalPoint = left.CameraFocalPoint
    right.CameraViewUp = left.CameraViewUp
    right.CameraParallelScale = left.CameraParallelScale
    right.CameraViewAngle = left.CameraViewAngle

    # The colour map spans the data range of the last frame's surface (not the
    # first frame's: the views show the last time step).
    def error_range(step):
        fit.UpdatePipeline(step)
        data = sm.Fetch(fit, idx=1)
        return data.GetPointData().GetArray("RelativeReconstructionError").GetRange()

    first_range = error_range(steps[0])
    lo, hi = error_range(last)
    assert hi > lo >= 0.0, (lo, hi)
    assert abs(first_range[1] - hi) > 1e-3 * hi, (first_range, (lo, hi))
    points = list(lut.RGBPoints)
    assert abs(points[0] - lo) <= 1e-12 + 1e-9 * hi and abs(points[-4] - hi) <= 1e-9 * hi, \
        ("colour map range %g..%g is not the last frame's error range %g..%g"
         % (points[0], points[-4], lo, hi))
    # The default map, Cool to Warm: blue at the low end, red at the high end.
    low_rgb, high_rgb = points[1:4], points[-3:]
    assert low_rgb[2] > low_rgb[0] + 0.3 and high_rgb[0] > high_rgb[2] + 0.3, (low_rgb, high_rgb)

    folder = tempfile.mkdtemp(prefix="dmat_render_")
    try:
        path = os.path.join(folder, "render_surface_error.png")
        SaveScreenshot(path, layout, ImageResolution=[WIDTH, HEIGHT])
        assert os.path.getsize(path) > 0, path
        # Copy for humans first, so that a failing check can be looked at.
        out_dir = os.path.join(t.BINARY_DIR, "Testing")
        os.makedirs(out_dir, exist_ok=True)
        shutil.copy(path, os.path.join(out_dir, "render_surface_error.png"))
        check_png(path, envelope_proxy is not None)
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    print("test_render: all checks passed (%.1f s); the image is in %s"
          % (time.time() - start, os.path.join(out_dir, "render_surface_error.png")))


def check_png(path, with_envelope):
    png = vtkPNGReader()
    png.SetFileName(path)
    png.Update()
    image = png.GetOutput()
    dims = image.GetDimensions()
    assert (dims[0], dims[1]) == (WIDTH, HEIGHT), dims
    scalars = image.GetPointData().GetScalars()
    n = scalars.GetNumberOfComponents()
    assert n in (3, 4), n
    raw = bytes(memoryview(scalars))
    assert len(raw) == WIDTH * HEIGHT * n
    counts = {}
    surface_blue = surface_red = surface_warm = 0  # left view, above the colour bar
    bar_blue = bar_red = 0
    right_coloured = 0  # right view: anything but the white background
    for y in range(HEIGHT):  # row 0 is the bottom of the image
        row = y * WIDTH * n
        for x in range(WIDTH):
            i = row + x * n
            rgb = (raw[i], raw[i + 1], raw[i + 2])
            counts[rgb] = counts.get(rgb, 0) + 1
            if x >= WIDTH // 2:
                if rgb != (255, 255, 255):
                    right_coloured += 1
                continue
            in_bar = y < BAR_ROWS * HEIGHT
            if not in_bar and rgb != (255, 255, 255) and rgb[0] > rgb[2] + 15:
                surface_warm += 1  # the warm half of the map (r > b), red or not
            kind = classify(*rgb)
            if kind is None:
                continue
            if kind == "blue":
                if in_bar:
                    bar_blue += 1
                else:
                    surface_blue += 1
            else:
                if in_bar:
                    bar_red += 1
                else:
                    surface_red += 1
    total = WIDTH * HEIGHT
    background, most = max(counts.items(), key=lambda item: item[1])
    distinct = len({(r >> 3, g >> 3, b >> 3) for (r, g, b) in counts})
    print("image %dx%d: %d distinct colours (%d at 5 bits); most common %s on %.1f%% of pixels"
          % (dims[0], dims[1], len(counts), distinct, background, 100.0 * most / total))
    print("left view: surface %d blue-ish, %d red-ish, %d warm pixels; colour bar %d blue-ish, "
          "%d red-ish" % (surface_blue, surface_red, surface_warm, bar_blue, bar_red))
    print("right view: %d non-background pixels" % right_coloured)
    assert most <= 0.95 * total, "blank image: %s covers %.1f%%" % (background, 100.0 * most / total)
    assert distinct >= 50, "only %d distinct colours" % distinct
    # The colour bar shows both ends of the map ...
    assert bar_blue >= 200 and bar_red >= 200, (bar_blue, bar_red)
    # ... and so does the surface: mostly small errors (blue), the joint large (red).
    assert surface_blue >= 5000, surface_blue
    # (about 45 red and 300 warm pixels at the joint at 1200x600)
    assert surface_red >= 15, surface_red
    assert surface_warm >= 100, surface_warm
    # The envelope (or, without it, the medial mesh's three spheres as points) is drawn on the right.
    assert right_coloured >= (0.05 * (total // 2) if with_envelope else 500), right_coloured


if __name__ == "__main__":
    main()
