"""The heatmaps: the surface coloured by RelativeReconstructionError beside
the fitted envelope, rendered by ParaView with one colour scale shared by
all of them. They need a display (an X server, or an EGL/OSMesa ParaView)."""

import math
import os

from .messages import say
from .plots import pct

HEATMAP_WIDTH = 1200  # pixels of a heatmap: two views side by side
# Pixels of each view kept free: the three label lines at the top, the colour
# bar at the bottom, a margin at the sides. The image's height follows the
# surface's shape (a galloping horse is twice as wide as high), within limits.
LABEL_BAND, BAR_BAND, SIDE_MARGIN = 72, 110, 24
HEATMAP_HEIGHTS = (360, 900)
ENVELOPE_RESOLUTION = 24


def polydata_text(data):
    """`data` as the text of a VTK XML PolyData file (binary arrays, base64)."""
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

    writer = vtkXMLPolyDataWriter()
    writer.WriteToOutputStringOn()
    writer.SetDataModeToBinary()
    writer.SetInputData(data)
    if not writer.Write():
        raise RuntimeError("the heatmap's data could not be written as text")
    return writer.GetOutputString()


def heatmap_name(ref, frame):
    return "heatmap_ref%02d_frame%02d.png" % (ref, frame)


def display_problem():
    """None when ParaView can render here, else why not (no X server)."""
    try:
        from vtkmodules.vtkRenderingCore import vtkRenderWindow
        import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
        window = vtkRenderWindow()
        kind = window.GetClassName()
    except Exception as e:  # noqa: BLE001
        return "no render window (%s)" % e
    if not kind.startswith("vtkX"):
        return None  # EGL, OSMesa, Cocoa or Win32: no X server needed
    display = os.environ.get("DISPLAY")
    if not display:
        return "no display (DISPLAY is not set)"
    try:
        import ctypes
        import ctypes.util
        x11 = ctypes.CDLL(ctypes.util.find_library("X11") or "libX11.so.6")
        x11.XOpenDisplay.restype = ctypes.c_void_p
        x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
        x11.XCloseDisplay.argtypes = [ctypes.c_void_p]
        handle = x11.XOpenDisplay(display.encode())
        if not handle:
            return "cannot open display %s" % display
        x11.XCloseDisplay(handle)
    except OSError:
        pass  # no libX11 to ask: let ParaView try
    return None


def view_direction(bounds):
    """Look along the thinnest axis of the bounds (a side view of an animal),
    with +y up (+z when y is the thinnest)."""
    extents = [bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4]]
    axis = min(range(3), key=lambda d: extents[d])
    direction = [0.0, 0.0, 0.0]
    direction[axis] = 1.0
    up = [0.0, 0.0, 1.0] if axis == 1 else [0.0, 1.0, 0.0]
    return direction, up


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def projected_extents(bounds, direction, up):
    """Width and height of the bounding box as seen looking along -direction
    with `up` up (parallel projection)."""
    right = cross([-d for d in direction], up)
    extents = [bounds[2 * d + 1] - bounds[2 * d] for d in range(3)]
    return (sum(abs(r) * e for r, e in zip(right, extents)),
            sum(abs(u) * e for u, e in zip(up, extents)))


def heatmap_size(bounds, direction, up):
    """(width, height) of the heatmap image: the surface drawn as wide as a
    view allows, plus the label and colour-bar bands."""
    width, height = projected_extents(bounds, direction, up)
    view_width = HEATMAP_WIDTH // 2
    drawn = (view_width - 2 * SIDE_MARGIN) * height / max(width, 1e-300)
    total = int(math.ceil(LABEL_BAND + BAR_BAND + drawn + 16))
    return HEATMAP_WIDTH, max(HEATMAP_HEIGHTS[0], min(HEATMAP_HEIGHTS[1], total))


def parallel_framing(bounds, direction, up, size):
    """(focal point, parallel scale) that draw the box as large as fits
    between the bands of a view of `size` pixels, centred in that room."""
    view_width, view_height = size[0] // 2, size[1]
    width, height = projected_extents(bounds, direction, up)
    room_width = view_width - 2 * SIDE_MARGIN
    room_height = view_height - LABEL_BAND - BAR_BAND
    # The parallel scale is half the view's height in world units.
    scale = 0.5 * view_height * max(width / room_width, height / room_height, 1e-300)
    per_pixel = 2.0 * scale / view_height
    # The room's centre lies (BAR_BAND - LABEL_BAND) / 2 pixels above the
    # view's: the focal point (the view's centre) goes that far below the box's.
    lift = 0.5 * (BAR_BAND - LABEL_BAND) * per_pixel
    centre = [(bounds[2 * d] + bounds[2 * d + 1]) / 2.0 for d in range(3)]
    return [c - lift * u for c, u in zip(centre, up)], scale


def union_bounds(datasets):
    union = [math.inf, -math.inf] * 3
    for data in datasets:
        b = data.GetBounds()
        for d in range(3):
            union[2 * d] = min(union[2 * d], b[2 * d])
            union[2 * d + 1] = max(union[2 * d + 1], b[2 * d + 1])
    return union


def shared_colour_range(surfaces, color_max=None):
    """One colour scale for every heatmap: 0 .. the 99th percentile of the
    vertex errors of all of them (larger errors in the top colour), or
    color_max. Returns ((low, high), a note on where the top comes from)."""
    values = []
    for surface in surfaces:
        array = surface.GetPointData().GetArray("RelativeReconstructionError")
        # A surface fetched from pieces (its input split over MPI ranks) has
        # the points the pieces share more than once: each vertex counts
        # once, by its global id, as in one process.
        ids = surface.GetPointData().GetGlobalIds()
        seen = set()
        for i in range(array.GetNumberOfTuples()):
            if ids is not None:
                key = ids.GetTuple1(i)
                if key in seen:
                    continue
                seen.add(key)
            values.append(array.GetValue(i))
    values.sort()
    if color_max:
        color_range = (0.0, color_max)
        note = "--color-max"
    else:
        top = values[max(0, int(math.ceil(0.99 * len(values))) - 1)] if values else 0.0
        color_range = (0.0, top if top > 0 else (values[-1] if values and values[-1] > 0
                                                 else 1e-12))
        note = "99th percentile of the vertex errors shown"
    note += "; largest %.4f %%" % (pct(values[-1]) if values else 0.0)
    return color_range, note


class HeatmapRenderer:
    """Two render views side by side in one layout: the surface coloured by the
    relative error (percent, the shared scale) and the fitted envelope. Its
    proxies, views and layout belong to the study's ProxyOwner."""

    ARRAY = "RelativeErrorPercent"

    def __init__(self, owner, name, color_range, spheres_label, scale_note, direction, size):
        simple = self.simple = owner.simple
        self.owner = owner
        self.name = name
        self.spheres_label = spheres_label
        self.scale_note = scale_note
        self.direction = direction
        self.size = size
        self.layout = owner.own_layout(simple.CreateLayout("DMAT study heatmaps"))
        self.left = owner.own_view(simple.CreateView("RenderView"))
        simple.AssignViewToLayout(view=self.left, layout=self.layout, hint=0)
        self.layout.SplitHorizontal(0, 0.5)
        self.right = owner.own_view(simple.CreateView("RenderView"))
        simple.AssignViewToLayout(view=self.right, layout=self.layout, hint=2)
        for view in (self.left, self.right):
            view.OrientationAxesVisibility = 0
            try:
                view.UseColorPaletteForBackground = 0
            except AttributeError:
                pass
            view.Background = [1.0, 1.0, 1.0]
        self.lut = simple.GetColorTransferFunction(self.ARRAY)
        self.lut.ApplyPreset("Cool to Warm", True)
        self.lut.AutomaticRescaleRangeMode = "Never"
        self.range = (pct(color_range[0]), pct(color_range[1]))
        self.lut.RescaleTransferFunction(*self.range)
        simple.GetOpacityTransferFunction(self.ARRAY).RescaleTransferFunction(*self.range)
        self.built = False

    def build(self, surface_data, mesh_data):
        """The pipeline, made once: two static sources (the fetched surface and
        medial mesh of the frame being drawn, as text) -> percent calculator /
        envelope,
        shown in the two views with their labels and the colour bar."""
        simple, own = self.simple, self.owner.own
        views = (self.left, self.right)

        def producer(data, name):
            # The fetched data is on the client; the plugin's DMATPolyDataFromText
            # sends it to every rank as text (the first rank's piece; empty
            # pieces on the others, which the filters below accept quietly).
            # A PVTrivialProducer's data would sit on the client's side only:
            # under MPI the other ranks' producers, without data, log an error
            # on every render.
            from paraview import servermanager as sm
            proxy = sm._getPyProxy(sm.CreateProxy("internal_sources", "DMATPolyDataFromText"))
            controller = sm.ParaViewPipelineController()
            controller.PreInitializeProxy(proxy)
            proxy.InputString = polydata_text(data)
            controller.PostInitializeProxy(proxy)
            controller.RegisterPipelineProxy(proxy, name)
            own(proxy, views)
            proxy.UpdatePipeline()
            return proxy

        # (with data from the start: the GUI checks the Calculator's properties
        # against its input's arrays)
        self.surface_source = producer(surface_data, "DMAT heatmap surface")
        self.mesh_source = producer(mesh_data, "DMAT heatmap medial mesh")
        self.calc = own(simple.Calculator(Input=self.surface_source, ResultArrayName=self.ARRAY,
                                          Function="RelativeReconstructionError*100"), views)
        self.envelope = own(simple.MedialMeshEnvelope(Input=self.mesh_source,
                                                      Resolution=ENVELOPE_RESOLUTION), views)
        self.label = own(simple.Text(Text=""), views)
        self.label_right = own(simple.Text(Text="fitted envelope (MedialMeshEnvelope)\n%s"
                                           % self.spheres_label), views)
        self.built = True

    def show(self):
        simple = self.simple
        surface = simple.Show(self.calc, self.left)
        simple.ColorBy(surface, ("POINTS", self.ARRAY))
        self.lut.AutomaticRescaleRangeMode = "Never"
        self.lut.RescaleTransferFunction(*self.range)
        surface.SetScalarBarVisibility(self.left, True)
        bar = simple.GetScalarBar(self.lut, self.left)
        bar.Title = "relative error (% of diagonal)"
        bar.ComponentTitle = ""
        bar.Orientation = "Horizontal"
        bar.WindowLocation = "Lower Center"
        bar.ScalarBarLength = 0.7
        bar.TitleColor = bar.LabelColor = [0.0, 0.0, 0.0]
        bar.TitleFontSize = 20
        bar.LabelFontSize = 18
        bar.ScalarBarThickness = 28
        bar.RangeLabelFormat = "%-#.3f"
        bar.AddRangeLabels = 1
        shell = simple.Show(self.envelope, self.right)
        simple.ColorBy(shell, None)
        shell.DiffuseColor = shell.AmbientColor = [0.72, 0.74, 0.78]
        shell.Specular = 0.2
        for text, view in ((self.label, self.left), (self.label_right, self.right)):
            shown = simple.Show(text, view)
            shown.WindowLocation = "Upper Left Corner"
            shown.FontSize = 18
            shown.Color = [0.0, 0.0, 0.0]

    def render_frame(self, surface_data, mesh_data, ref, frame, row, count, path):
        """One heatmap into `path`: the fetched surface (with its error arrays)
        and medial mesh of `frame` fitted with reference frame `ref`, as static
        data (so no time request can bring another frame)."""
        simple = self.simple
        first = not self.built
        if first:
            self.build(surface_data, mesh_data)
        for source, data in ((self.surface_source, surface_data), (self.mesh_source, mesh_data)):
            source.InputString = polydata_text(data)
            source.SMProxy.InvokeCommand("Reread")
        self.label.Text = (
            "%s: reference frame %d, frame %d (0..%d)\nmean %.3f %%, max %.3f %% of the diagonal\n"
            "shared colour scale%s"
            % (self.name, ref, frame, count - 1, pct(row["mean"]), pct(row["max"]), self.scale_note))
        for proxy in (self.calc, self.envelope):
            proxy.UpdatePipeline()
        if first:
            self.show()
        self.left.Update()
        self.right.Update()
        self.place_camera(surface_data.GetBounds())
        # The layout at the image's own size: no magnification, so the
        # labels and the colour bar keep their pixel sizes (the bands).
        self.layout.SetSize(*self.size)
        simple.SaveScreenshot(path, self.layout, ImageResolution=list(self.size),
                              FontScaling="Do not scale fonts")

    def place_camera(self, bounds):
        """A parallel projection that fills the room between the label and
        the colour bar with this frame's surface; the envelope's view gets
        the same camera."""
        direction, up = self.direction
        focal, scale = parallel_framing(bounds, direction, up, self.size)
        diagonal = math.sqrt(sum((bounds[2 * d + 1] - bounds[2 * d]) ** 2 for d in range(3)))
        for view in (self.left, self.right):
            view.CameraParallelProjection = 1
            view.CameraFocalPoint = focal
            view.CameraPosition = [f + 2.0 * max(diagonal, 1e-300) * d
                                   for f, d in zip(focal, direction)]
            view.CameraViewUp = up
            view.CameraParallelScale = scale
            # (no ResetCamera: it would undo the framing; the clipping range
            # follows the data by itself)


def render_heatmaps(owner, out, shown, refs, frames, results, count, name, spheres_label,
                    color_max):
    """Renders every (reference, frame) of `shown` ({(ref, frame): (surface,
    mesh)}) into `out` with one colour scale; writes heatmaps.csv. Returns the
    final paths written (heatmaps.csv first); a rendering failure is reported
    and skips the heatmaps."""
    color_range, note = shared_colour_range([surface for surface, _ in shown.values()],
                                            color_max)
    say("heatmaps: reference frames %s x frames %s, one colour scale %.4f .. %.4f %% of "
        "the diagonal (%s)" % (refs, frames, pct(color_range[0]), pct(color_range[1]), note))
    rendered = []
    try:
        bounds = union_bounds(s for s, _ in shown.values())
        direction = view_direction(bounds)
        renderer = HeatmapRenderer(owner, name, color_range, spheres_label,
                                   "; above %.3f %%: dark red" % pct(color_range[1]),
                                   direction, heatmap_size(bounds, *direction))
        for ref in refs:
            for frame in frames:
                surface, mesh = shown[(ref, frame)]
                png = heatmap_name(ref, frame)
                renderer.render_frame(surface, mesh, ref, frame, results[ref]["rows"][frame],
                                      count, out.file(png))
                rendered.append((png, ref, frame))
    except Exception as e:  # noqa: BLE001
        say("note: rendering the heatmaps failed (%s: %s): skipped" % (type(e).__name__, e))
        for png, _, _ in rendered:
            out.drop(png)
        rendered = []
    if not rendered:
        return []
    rows = [[png, ref, frame, repr(results[ref]["rows"][frame]["mean"]),
             repr(results[ref]["rows"][frame]["max"]), repr(color_range[0]), repr(color_range[1])]
            for png, ref, frame in rendered]
    listing = out.write_csv("heatmaps.csv", ["file", "reference_frame", "frame", "mean", "max",
                                             "color_min", "color_max"], rows)
    return [listing] + [out.final(png) for png, _, _ in rendered]
