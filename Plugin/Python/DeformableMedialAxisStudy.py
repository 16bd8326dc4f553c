# ParaView macro: the Deformable Medial Axis reference-frame study on the
# active source.
#
# Select the animated surface (e.g. the OBJ series reader, a .pvd, or a
# Deformable Medial Mesh filter, whose input and parameters are then used) in
# the Pipeline Browser and run Macros > DeformableMedialAxisStudy. It fits the
# sequence with reference frames 0 and 18 (clamped to the last frame), 200
# spheres built on each, and writes errors.csv, reference_frames.png and the
# heatmaps into ~/dmat-study/<source>-<date>-<time>/ (or $DMAT_STUDY_OUT),
# and opens reference_frames.png in a new layout tab with that folder written
# below it; the folder and any error also go to ParaView's Output Messages
# window (an error pops it up), so no Python shell is needed.
#
# Install: Macros > Import new macro... and pick this file (ParaView copies it
# into ~/.config/ParaView/Macros/), or run
#   pvpython <plugin folder>/python/dmat_study.py --install-macro
# The study itself is the package dmat_study/ (beside dmat_study.py), found
# next to this file, in the loaded Deformable Medial Axis plugin's python/
# folder, or in STUDY_DIR below (--install-macro fills it in).
import os
import sys

STUDY_DIR = None


def _study_module():
    folders = []
    if STUDY_DIR:
        folders.append(STUDY_DIR)
    if "__file__" in globals():
        folders.append(os.path.dirname(os.path.abspath(__file__)))
    try:
        from paraview import servermanager as sm

        info = sm.vtkSMProxyManager.GetProxyManager().GetPluginManager().GetLocalInformation()
        for i in range(info.GetNumberOfPlugins()):
            if info.GetPluginName(i) == "DeformableMedialAxis" and info.GetPluginFileName(i):
                folders.append(os.path.join(os.path.dirname(info.GetPluginFileName(i)), "python"))
    except Exception:  # noqa: BLE001
        pass
    for entry in os.environ.get("PV_PLUGIN_PATH", "").split(os.pathsep):
        if entry:
            folders.append(os.path.join(entry, "DeformableMedialAxis", "python"))
    for folder in folders:
        if os.path.isfile(os.path.join(folder, "dmat_study", "__init__.py")):
            if folder not in sys.path:
                sys.path.insert(0, folder)
            import dmat_study

            return dmat_study
    raise ImportError("the dmat_study package not found (looked in %s): load the Deformable Medial Axis "
                      "plugin first" % ", ".join(folders))


try:
    _study_module().run_macro()
except ImportError as error:
    print("Deformable Medial Axis study: %s" % error)
    try:  # the GUI's Output Messages window, which pops up on an error
        from vtkmodules.vtkCommonCore import vtkOutputWindow

        vtkOutputWindow.GetInstance().DisplayErrorText(
            "Deformable Medial Axis study: %s\n" % error)
    except Exception:  # noqa: BLE001
        pass
