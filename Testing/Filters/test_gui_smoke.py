"""Smoke test of the `paraview` GUI with the plugin (PV_PLUGIN_PATH from ctest).

One file, two roles:

* outer (run by ctest with pvpython): starts
    run_with_xvfb.py -s "-screen 0 1280x1024x24" paraview --dr --script=<this file>
        --test-script=<empty.xml> --exit
  (run_with_xvfb.py: xvfb-run without its display-number race)
  in its own process group, kills the group if it has not exited within
  TIMEOUT seconds, and asserts that the marker file written by the inner run
  says OK. (ParaView 5.11 runs --script at startup, in its Python shell; an
  empty recorded test plus --exit then makes it quit by itself: a .py given to
  --test-script is not run by this build.)
* inner (run inside the GUI, DMAT_GUI_SMOKE_MARKER set): checks that the
  plugin is loaded and its proxies are registered (DeformableMedialMesh,
  MedialAxisTransform, MedialMeshReader, TriangleOBJSeriesReader,
  MedialMeshWriter, and MedialMeshEnvelope when present), runs a small fit on
  Data/bending-tube shown in the GUI's render view, and writes the marker:
  "OK" then one line per check, or "FAIL" and the reasons.

Usage (outer): pvpython test_gui_smoke.py <paraview> <Xvfb>
Exits 77 (skipped) when paraview or Xvfb is missing.
"""
import os
import sys

TIMEOUT = 90  # s; the GUI needs about 3 s
MARKER_VARIABLE = "DMAT_GUI_SMOKE_MARKER"

PROXIES = [  # (group, name, required)
    ("filters", "DeformableMedialMesh", True),
    ("filters", "MedialAxisTransform", True),
    ("sources", "MedialMeshReader", True),
    ("sources", "TriangleOBJSeriesReader", True),
    ("writers", "MedialMeshWriter", True),
    ("filters", "MedialMeshEnvelope", False),  # being written; reported either way
]


def inner(marker):
    """Runs inside the paraview GUI's Python: checks and writes the marker."""
    import traceback

    lines, problems = [], []
    try:
        import paraview.simple as simple
        from paraview import servermanager as sm

        import dmat_testing as t

        # The plugin is loaded (through PV_PLUGIN_PATH) ...
        plugins = sm.vtkSMProxyManager.GetProxyManager().GetPluginManager().GetLocalInformation()
        loaded = {plugins.GetPluginName(i): plugins.GetPluginLoaded(i)
                  for i in range(plugins.GetNumberOfPlugins())}
        if loaded.get("DeformableMedialAxis"):
            lines.append("plugin DeformableMedialAxis loaded")
        else:
            problems.append("plugin DeformableMedialAxis not loaded (plugins: %s)" % sorted(loaded))
        # ... and its proxies are registered, with paraview.simple functions.
        pxm = sm.ProxyManager().SMProxyManager
        for group, name, required in PROXIES:
            registered = pxm.GetPrototypeProxy(group, name) is not None
            function = callable(getattr(simple, name, None)) or group == "writers"
            if registered and function:
                lines.append("proxy %s/%s registered" % (group, name))
            elif required:
                problems.append("proxy %s/%s missing (prototype %s, paraview.simple.%s %s)"
                                % (group, name, registered, name, function))
            else:
                lines.append("proxy %s/%s not available yet (optional)" % (group, name))

        # A small pipeline in the GUI: the .ma opens with the plugin's reader,
        # the fit runs and its surface error shows in the render view.
        frames = t.tube_frames()
        reader = simple.TriangleOBJSeriesReader(FileNames=frames)
        medial = simple.OpenDataFile(t.tube_reference())
        if medial is None or medial.GetXMLName() != "MedialMeshReader":
            problems.append("OpenDataFile(.ma) did not pick MedialMeshReader: %s"
                            % (medial and medial.GetXMLName()))
            medial = simple.MedialMeshReader(FileNames=[t.tube_reference()])
        fit = simple.DeformableMedialMesh(Input=reader, ReferenceMedialMesh=medial)
        steps = list(reader.TimestepValues)
        fit.UpdatePipeline(steps[-1])
        view = simple.GetActiveViewOrCreate("RenderView")
        display = simple.Show(simple.OutputPort(fit, 1), view)
        simple.ColorBy(display, ("POINTS", "RelativeReconstructionError"))
        view.ViewTime = steps[-1]
        simple.Render(view)
        surface = sm.Fetch(fit, idx=1)
        count = surface.GetFieldData().GetArray("FitCount")
        if surface.GetNumberOfPoints() == 626 and count is not None and count.GetValue(0) == 1:
            lines.append("DeformableMedialMesh fitted %d frames and rendered in the GUI" % len(steps))
        else:
            problems.append("the fit in the GUI gave %d surface points, FitCount %s"
                            % (surface.GetNumberOfPoints(), count and count.GetValue(0)))
        check_macro_in_gui(simple, reader, lines, problems)
    except Exception:  # noqa: BLE001  (everything goes to the marker)
        problems.append("exception:\n" + traceback.format_exc())
    with open(marker, "w") as f:
        f.write(("FAIL\n" + "\n".join(problems) + "\n") if problems else "OK\n")
        f.write("\n".join(lines) + "\n")


def check_macro_in_gui(simple, reader, lines, problems):
    """The study macro as the Macros menu runs it, on the active source: a
    GUI user sees where the results went without the Python shell (the
    folder below the picture in the new layout; the Output Messages window
    gets it too)."""
    import tempfile

    out = os.path.join(tempfile.mkdtemp(prefix="dmat_gui_macro_"), "study")
    os.environ["DMAT_STUDY_OUT"] = out
    macro = os.path.join(os.environ["DMAT_SOURCE_DIR"], "Plugin", "Python",
                         "DeformableMedialAxisStudy.py")
    simple.SetActiveSource(reader)
    namespace = {"__name__": "__main__", "__file__": macro}
    with open(macro) as f:
        exec(compile(f.read(), macro, "exec"), namespace)
    if not os.path.isfile(os.path.join(out, "errors.csv")):
        problems.append("the macro wrote no errors.csv into %s" % out)
        return
    layouts = [name for (name, _), proxy in simple.GetLayouts().items()
               if name.startswith("DMAT study: ")]
    captions = [proxy.Text for (name, _), proxy in simple.GetSources().items()
                if name == "output folder"]
    if layouts and captions and out in captions[0]:
        lines.append("the macro opened layout %r with the caption %r" % (layouts[0], captions[0]))
    else:
        problems.append("the macro's result view: layouts %s, captions %s (expected %s)"
                        % (layouts, captions, out))


def outer(paraview, xvfb):
    import shutil
    import signal
    import subprocess
    import tempfile
    import time

    for program in (paraview, xvfb):
        if not program or not os.path.isfile(program) or not os.access(program, os.X_OK):
            print("SKIP: %r is not an executable (the paraview GUI and Xvfb are needed)" % program)
            sys.exit(77)
    # The launcher is plain Python: pvpython (ctest names it) or python3 runs it.
    interpreter = os.environ.get("DMAT_PVPYTHON") or shutil.which("python3")
    launcher = [interpreter, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                          "run_with_xvfb.py")]  # Testing/run_with_xvfb.py
    folder = tempfile.mkdtemp(prefix="dmat_gui_smoke_")
    try:
        marker = os.path.join(folder, "marker.txt")
        empty_test = os.path.join(folder, "empty.xml")
        with open(empty_test, "w") as f:
            f.write('<?xml version="1.0" ?>\n<pqevents>\n</pqevents>\n')
        command = launcher + ["-s", "-screen 0 1280x1024x24", paraview, "--dr",
                   "--script=" + os.path.abspath(__file__), "--test-script=" + empty_test,
                   "--test-directory=" + folder, "--exit"]
        env = dict(os.environ)
        env[MARKER_VARIABLE] = marker
        env.setdefault("XDG_RUNTIME_DIR", folder)
        print("running: %s" % " ".join(command), flush=True)
        start = time.time()
        # Its own process group: on a timeout, the launcher, Xvfb and paraview all go.
        child = subprocess.Popen(command, env=env, stdout=subprocess.PIPE,
                                 stderr=subprocess.STDOUT, text=True, start_new_session=True)
        try:
            output, _ = child.communicate(timeout=TIMEOUT)
        except subprocess.TimeoutExpired:
            os.killpg(child.pid, signal.SIGKILL)
            output, _ = child.communicate()
            print(output)
            raise AssertionError("paraview did not exit by itself within %d s" % TIMEOUT)
        elapsed = time.time() - start
        print(output.strip())
        print("paraview exited with %d after %.1f s" % (child.returncode, elapsed))
        assert os.path.exists(marker), "the script inside the GUI wrote no marker (did it run?)"
        with open(marker) as f:
            report = f.read()
        print("marker:\n" + report.strip())
        assert report.startswith("OK\n"), "the checks inside the GUI failed:\n" + report
        assert child.returncode == 0, "paraview exited with %d" % child.returncode
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    print("test_gui_smoke: all checks passed")


if __name__ == "__main__" or os.environ.get(MARKER_VARIABLE):
    if os.environ.get(MARKER_VARIABLE):
        inner(os.environ[MARKER_VARIABLE])
    else:
        if len(sys.argv) != 3:
            print(__doc__)
            sys.exit(2)
        outer(sys.argv[1], sys.argv[2])
