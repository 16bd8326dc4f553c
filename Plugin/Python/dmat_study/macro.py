"""The ParaView macro: its installation (--install-macro) and its body, the
study on the GUI's active source."""

import os
import re
import sys
import time

from .messages import PROG, StudyError, say
from .options import CORRESPONDENCES, MACRO_FILE, Options
from .pipeline import HERE
from .study import run_study


def macro_folder():
    base = os.environ.get("XDG_CONFIG_HOME") or os.path.join(os.path.expanduser("~"), ".config")
    return os.path.join(base, "ParaView", "Macros")


def install_macro():
    """Copies the macro into ParaView's macro folder, with the study's folder
    written into it (so the copy finds the study); returns its path."""
    source = os.path.join(HERE, MACRO_FILE)
    if not os.path.isfile(source):
        raise StudyError("%s is not in %s" % (MACRO_FILE, HERE))
    with open(source) as f:
        text = f.read()
    marker = "STUDY_DIR = None"
    if marker not in text:
        raise StudyError("%s has no '%s' line to fill in" % (source, marker))
    text = text.replace(marker, "STUDY_DIR = %r" % HERE, 1)
    folder = macro_folder()
    os.makedirs(folder, exist_ok=True)
    target = os.path.join(folder, MACRO_FILE)
    with open(target, "w") as f:
        f.write(text)
    say("installed the ParaView macro %s\n(it appears in the GUI's Macros menu at the next start "
        "of paraview, or after Macros > Import new macro... on it)" % target)
    return target


def options_of_fit(fit, options):
    """A DeformableMedialMesh selected in the GUI lends its parameters (and
    its reference medial mesh, which ties the study to its reference frame).
    Returns the reference medial mesh proxy or None."""
    options.spheres = fit.NumberOfSpheres
    options.sequence_spheres = fit.SequencePlacedSpheres
    options.arap_weight = fit.ARAPWeight
    options.update_arap_weight = fit.ARAPWeightAfterUpdates
    options.max_iterations = fit.MaxIterations
    options.tolerance = fit.ConvergenceTolerance
    options.optimize_radii = bool(fit.OptimizeRadii)
    rule = fit.CorrespondenceRule
    options.correspondence = CORRESPONDENCES[
        0 if rule in (0, "0") or str(rule).lower().startswith("squared") else 1]
    if fit.ReferenceMedialMesh is not None:
        options.references = [int(fit.ReferenceFrame)]
        return fit.ReferenceMedialMesh
    return None


def run_macro(out=None, show=True):
    """The macro's body: the study, with the defaults, on the active source of
    the ParaView GUI (or pvpython). A DeformableMedialMesh as the active source
    lends its input and its parameters. Prints the output folder; in the GUI
    opens reference_frames.png in a new layout."""
    from paraview import simple

    source = active = simple.GetActiveSource()
    if source is None:
        notify("Deformable Medial Axis study: select the animated surface (e.g. the OBJ series "
               "reader) in the Pipeline Browser first", error=True)
        return None
    options = Options(jobs=1)
    name = next((n for (n, _), p in simple.GetSources().items() if p == source), None)
    medial_source = None
    if source.GetXMLName() == "DeformableMedialMesh":
        fit = source
        source = fit.Input
        if source is None:
            notify("Deformable Medial Axis study: the selected Deformable Medial Mesh has no "
                   "input", error=True)
            return None
        medial_source = options_of_fit(fit, options)
        name = next((n for (n, _), p in simple.GetSources().items() if p == source), name)
    name = source_label(source) or name
    name = re.sub(r"[^A-Za-z0-9_.-]+", "_", os.path.splitext(name or "source")[0]) or "source"
    if out is None:
        out = os.environ.get("DMAT_STUDY_OUT") or os.path.join(
            os.path.expanduser("~"), "dmat-study", "%s-%s" % (name, time.strftime("%Y%m%d-%H%M%S")))
    options.out = out
    notify("Deformable Medial Axis study of %s: writing to %s" % (name, out))
    try:
        result = run_study(options, source=source, source_name=name, medial_source=medial_source)
    except StudyError as e:
        notify("%s: error: %s" % (PROG, e), error=True)
        return None
    finally:
        try:
            simple.SetActiveSource(active)
        except Exception:  # noqa: BLE001
            pass
    plot = os.path.join(result["out"], "reference_frames.png")
    if show and os.path.isfile(plot) and in_gui():
        try:
            show_image(simple, plot, "results in " + result["out"])
        except Exception as e:  # noqa: BLE001
            say("(could not show %s: %s)" % (plot, e))
    notify("Deformable Medial Axis study: results in %s" % result["out"])
    return result


def notify(message, error=False):
    """Prints the message and, in the GUI, puts it in ParaView's Output
    Messages window too (a macro's print goes only to the Python shell, which
    a GUI user may never open); an error pops that window up."""
    say(message)
    if not in_gui():
        return
    try:
        from vtkmodules.vtkCommonCore import vtkOutputWindow
        window = vtkOutputWindow.GetInstance()
        if error:
            window.DisplayErrorText(message + "\n")
        else:
            window.DisplayText(message + "\n")
    except Exception:  # noqa: BLE001  (the message is printed anyway)
        pass


def source_label(source):
    """A reader's data name: the folder of its OBJ frames, or the .pvd's stem."""
    for prop in ("FileNames", "FileName"):
        try:
            value = source.GetPropertyValue(prop)
        except Exception:  # noqa: BLE001
            continue
        files = [value] if isinstance(value, str) else list(value or [])
        if not files or not files[0]:
            continue
        if len(files) > 1:
            return os.path.basename(os.path.dirname(os.path.abspath(files[0])))
        return os.path.splitext(os.path.basename(files[0]))[0]
    return None


def in_gui():
    """True inside the paraview GUI (its Python shell or a macro)."""
    program = ""
    try:
        program = os.path.realpath("/proc/self/exe")
    except OSError:
        pass
    if not program or not os.path.exists(program):
        program = sys.argv[0] if sys.argv and sys.argv[0] else sys.executable
    name = os.path.basename(program).lower()
    return name.startswith("paraview") and not name.startswith(("pvpython", "pvbatch"))


def show_image(simple, path, caption=None):
    """Opens a PNG in a new layout with a 2D render view (the GUI's result
    view), with `caption` (the output folder) written below the picture."""
    image = simple.PNGSeriesReader(FileNames=[path])
    simple.RenameSource(os.path.basename(path), image)
    layout = simple.CreateLayout("DMAT study: " + os.path.basename(os.path.dirname(path)))
    view = simple.CreateView("RenderView")
    simple.AssignViewToLayout(view=view, layout=layout, hint=0)
    view.InteractionMode = "2D"
    view.OrientationAxesVisibility = 0
    shown = simple.Show(image, view)
    try:
        shown.MapScalars = 0  # the PNG's own colours
    except AttributeError:
        pass
    image.UpdatePipeline()
    bounds = image.GetDataInformation().GetBounds()
    view.ResetCamera(False)
    view.CameraParallelProjection = 1
    view.CameraParallelScale = 0.56 * (bounds[3] - bounds[2])
    if caption:
        text = simple.Text(Text=caption)
        simple.RenameSource("output folder", text)
        label = simple.Show(text, view)
        label.WindowLocation = "Lower Left Corner"
        label.FontSize = 12
    simple.Render(view)
