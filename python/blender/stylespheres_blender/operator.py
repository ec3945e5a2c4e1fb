"""bpy.ops.stylespheres.render(style=PATH, filepath=OUT, preset='default'|'paper', transparent=False,
dump=''): renders the scene's active camera at the scene's resolution in the style of a drawn
sphere, writes filepath and loads it into an image datablock.

With animation=True it renders the scene's frame range (frame_start to frame_end by frame_step) in
the temporal mode (animation.py): filepath is then a printf pattern numbered by the frame, and
video=PATH.mp4 also writes an MP4 at the scene's fps. The scene is set to each frame in turn and
read there; its current frame is restored at the end. Esc (from the panel) or an error stops it
with no video written; the pictures already written stay.

Arguments not given come from the scene's settings (the render properties' Stylespheres panel).
Called from a script (EXEC) it runs to the end and returns; from the panel's button (INVOKE) the
stylespheres work runs in a thread while Blender stays responsive, with the stage and its share of
the work in the status bar and the progress indicator. The scene is read on Blender's thread before
the work starts, so editing the scene meanwhile does not change the render.
"""
import os
import threading
import time

import bpy

from . import animation, locate, pipeline, scene, settings

# What the last render did: stages and their seconds, files, the options used, the image datablock,
# and every progress report. Read by the add-on's test and the panel.
LAST_RUN = {}


def preference_folder(context):
    addon = context.preferences.addons.get(__package__)
    return addon.preferences.module_folder if addon else ""


def output_path(path):
    """An output path as Blender means it: // is the .blend file's folder, or the temporary folder
    while the file is unsaved."""
    if path.startswith("//") and not bpy.data.filepath:
        return os.path.join(bpy.app.tempdir, path[2:])
    return os.path.abspath(bpy.path.abspath(path))


class Progress:
    """Stage and share of the work: the status bar's text and the window manager's indicator on
    Blender's thread; a line on stdout in background mode."""

    def __init__(self, context):
        self.context = context
        self.reports = []
        self.background = bpy.app.background
        context.window_manager.progress_begin(0, 100)

    def __call__(self, stage, fraction):
        self.reports.append((stage, fraction))
        if self.background:
            print(f"stylespheres: {stage} ({fraction:.0%})", flush=True)
        else:
            self.show(stage, fraction)

    def show(self, stage, fraction, seconds=None):
        wm = self.context.window_manager
        wm.progress_update(int(round(100 * fraction)))
        if self.context.workspace is not None:
            elapsed = f", {seconds:.1f} s" if seconds is not None else ""
            self.context.workspace.status_text_set(f"Stylespheres: {stage} ({fraction:.0%}{elapsed})")

    def end(self):
        self.context.window_manager.progress_end()
        if not self.background and self.context.workspace is not None:
            self.context.workspace.status_text_set(None)


class STYLESPHERES_OT_render(bpy.types.Operator):
    """Render the active camera in the style of a drawn sphere (stylespheres)"""

    bl_idname = "stylespheres.render"
    bl_label = "Render Stylespheres"
    bl_options = {"REGISTER"}

    style: bpy.props.StringProperty(name="Style", subtype="FILE_PATH",
                                    description="An atlas JSON or a drawing of a sphere (calibrated on the fly)")
    filepath: bpy.props.StringProperty(name="Output", subtype="FILE_PATH", description="The picture written")
    preset: bpy.props.EnumProperty(name="Preset", default="default", items=[
        ("default", "Default", "the coherent mode"), ("paper", "Paper", "the paper's targeted search")])
    transparent: bpy.props.BoolProperty(name="Transparent", default=False,
                                        description="RGBA with the coverage as alpha (PNG)")
    dump: bpy.props.StringProperty(name="Dump", subtype="DIR_PATH",
                                   description="A folder for normals.png, mask.png, envmap.png, source.png")
    animation: bpy.props.BoolProperty(name="Animation", default=False,
                                      description="Render the scene's frame range in the temporal mode")
    video: bpy.props.StringProperty(name="Video", subtype="FILE_PATH",
                                    description="With animation: an MP4 of every frame at the scene's fps")

    def _given(self, name, fallback):
        return getattr(self, name) if self.properties.is_property_set(name) else fallback

    def prepare(self, context):
        """The module, the job and the scene's arrays, read on Blender's thread."""
        ss, _ = locate.find(preference_folder(context))
        settings.register(ss)
        s = context.scene.stylespheres
        preset = self._given("preset", s.preset)
        dump = self._given("dump", s.dump)
        job = pipeline.Job(
            style=bpy.path.abspath(self._given("style", s.style)),
            filepath=output_path(self._given("filepath", s.filepath)),
            options=settings.synth_options(ss, s, preset),
            load=settings.mesh_options(ss, s),
            transparent=self._given("transparent", s.transparent),
            dump=output_path(dump) if dump else "")
        pipeline.check_outputs(job)
        depsgraph = context.evaluated_depsgraph_get()
        camera = scene.camera_view(context.scene, depsgraph)
        geometry = scene.geometry(depsgraph)
        return ss, job, geometry, camera

    def finish(self, context, job, camera, outcome, reports):
        image = bpy.data.images.load(job.filepath, check_existing=True)
        image.reload()
        for area in context.screen.areas if context.screen else []:
            if area.type == "IMAGE_EDITOR":
                area.spaces.active.image = image
        LAST_RUN.clear()
        LAST_RUN.update(stages=outcome.stages, files=outcome.files, options=repr(job.options),
                        load=repr(job.load), image=image.name, progress=reports, camera=camera.name,
                        object_pixels=outcome.object_pixels)
        total = sum(seconds for _, seconds in outcome.stages)
        self.report({"INFO"}, f"Stylespheres: wrote {job.filepath} ({camera.width}x{camera.height}, {total:.1f} s)")

    def execute(self, context):
        if self.animation:
            return self.execute_animation(context)
        try:
            ss, job, geometry, camera = self.prepare(context)
        except (ImportError, ValueError) as e:
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        progress = Progress(context)
        try:
            outcome = pipeline.run(ss, job, geometry, camera, progress)
        except ValueError as e:
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        finally:
            progress.end()
        self.finish(context, job, camera, outcome, progress.reports)
        return {"FINISHED"}

    # From the panel: the same work in a thread, the status bar updated from a timer.
    def invoke(self, context, event):
        if bpy.app.background:
            return self.execute(context)
        if self.animation:
            return self.invoke_animation(context)
        try:
            ss, self._job, geometry, self._camera = self.prepare(context)
        except (ImportError, ValueError) as e:
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        self._progress = Progress(context)
        self._state = {"stage": "starting", "fraction": 0.0, "outcome": None, "error": None}
        self._started = time.perf_counter()

        def work():
            def progress(stage, fraction):  # no bpy here: the timer shows it
                self._state.update(stage=stage, fraction=fraction)
                self._progress.reports.append((stage, fraction))
            try:
                self._state["outcome"] = pipeline.run(ss, self._job, geometry, self._camera, progress)
            except Exception as e:  # reported on Blender's thread
                self._state["error"] = e

        self._thread = threading.Thread(target=work, name="stylespheres render", daemon=True)
        self._thread.start()
        self._timer = context.window_manager.event_timer_add(0.1, window=context.window)
        context.window_manager.modal_handler_add(self)
        return {"RUNNING_MODAL"}

    def modal(self, context, event):
        if self.animation:
            return self.modal_animation(context, event)
        if event.type != "TIMER":
            return {"PASS_THROUGH"}
        if self._thread.is_alive():
            self._progress.show(self._state["stage"], self._state["fraction"], time.perf_counter() - self._started)
            return {"RUNNING_MODAL"}
        context.window_manager.event_timer_remove(self._timer)
        self._progress.end()
        if self._state["error"] is not None:
            self.report({"ERROR"}, str(self._state["error"]))
            return {"CANCELLED"}
        self.finish(context, self._job, self._camera, self._state["outcome"], self._progress.reports)
        return {"FINISHED"}

    # ---- the frame range (animation=True)

    def prepare_animation(self, context):
        ss, _ = locate.find(preference_folder(context))
        settings.register(ss)
        sc, s = context.scene, context.scene.stylespheres
        video = self._given("video", s.video)
        job = animation.SequenceJob(
            style=bpy.path.abspath(self._given("style", s.style)),
            pattern=output_path(self._given("filepath", s.frames_filepath)),
            frames=list(range(sc.frame_start, sc.frame_end + 1, sc.frame_step)),
            options=settings.synth_options(ss, s, self._given("preset", s.preset)),
            load=settings.mesh_options(ss, s),
            transparent=self._given("transparent", s.transparent),
            video=output_path(video) if video else "",
            fps=sc.render.fps / sc.render.fps_base)
        return animation.SequenceRun(ss, job)

    @staticmethod
    def read_frame(context, run, number):
        """The scene at frame `number`, read on Blender's thread."""
        context.scene.frame_set(number)
        depsgraph = context.evaluated_depsgraph_get()
        return scene.geometry(depsgraph, run.cuts), scene.camera_view(context.scene, depsgraph)

    def finish_animation(self, context, run, reports):
        outcome = run.finish()
        last = outcome.files[-1]
        image = bpy.data.images.load(last, check_existing=True)
        image.reload()
        LAST_RUN.clear()
        LAST_RUN.update(stages=[("frames", outcome.seconds)], files=outcome.files, options=repr(run.job.options),
                        load=repr(run.job.load), image=image.name, progress=reports, video=outcome.video,
                        with_history=outcome.with_history, without_history=outcome.without_history)
        dropped = (f"; drawn without history where the triangles changed: frames "
                   f"{', '.join(map(str, outcome.without_history))}" if outcome.without_history else "")
        video = f" and {outcome.video}" if outcome.video else ""
        self.report({"INFO"}, f"Stylespheres: wrote {len(outcome.files)} frames to {run.job.pattern}{video} "
                              f"({outcome.seconds:.1f} s){dropped}")

    def execute_animation(self, context):
        current = context.scene.frame_current
        progress = None
        try:
            run = self.prepare_animation(context)
            progress = Progress(context)
            try:
                frames = run.job.frames
                for k, number in enumerate(frames):
                    progress(f"frame {number} ({k + 1} of {len(frames)})", k / len(frames))
                    run.draw(number, *self.read_frame(context, run, number))
            except BaseException:
                run.discard()
                raise
        except (ImportError, ValueError) as e:
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        finally:
            context.scene.frame_set(current)
            if progress is not None:
                progress.end()
        try:
            self.finish_animation(context, run, progress.reports)
        except ValueError as e:
            run.discard()
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        return {"FINISHED"}

    # From the panel: each frame is read on Blender's thread at a timer tick, and drawn in a thread.
    def invoke_animation(self, context):
        try:
            self._run = self.prepare_animation(context)
        except (ImportError, ValueError) as e:
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        self._current = context.scene.frame_current
        self._progress = Progress(context)
        self._next, self._thread, self._error, self._cancelled = 0, None, None, False
        self._started = time.perf_counter()
        self._timer = context.window_manager.event_timer_add(0.05, window=context.window)
        context.window_manager.modal_handler_add(self)
        return {"RUNNING_MODAL"}

    def _end_animation(self, context):
        context.window_manager.event_timer_remove(self._timer)
        context.scene.frame_set(self._current)
        self._progress.end()

    def modal_animation(self, context, event):
        if event.type == "ESC":
            self._cancelled = True
            return {"RUNNING_MODAL"}
        if event.type != "TIMER":
            return {"PASS_THROUGH"}
        frames = self._run.job.frames
        if self._thread is not None and self._thread.is_alive():
            self._progress.show(self._stage, (self._next - 1) / len(frames), time.perf_counter() - self._started)
            return {"RUNNING_MODAL"}
        if self._error is not None or self._cancelled:
            self._run.discard()
            self._end_animation(context)
            self.report({"ERROR"} if self._error else {"WARNING"},
                        str(self._error) if self._error else "Stylespheres: animation cancelled; no video written")
            return {"CANCELLED"}
        if self._next == len(frames):
            self._end_animation(context)
            try:
                self.finish_animation(context, self._run, self._progress.reports)
            except ValueError as e:
                self._run.discard()
                self.report({"ERROR"}, str(e))
                return {"CANCELLED"}
            return {"FINISHED"}
        number = frames[self._next]
        try:
            geometry, camera = self.read_frame(context, self._run, number)
        except ValueError as e:
            self._error = e
            return {"RUNNING_MODAL"}
        self._stage = f"frame {number} ({self._next + 1} of {len(frames)})"
        self._progress.reports.append((self._stage, self._next / len(frames)))
        self._next += 1

        def work():
            try:
                self._run.draw(number, geometry, camera)
            except Exception as e:  # reported on Blender's thread
                self._error = e

        self._thread = threading.Thread(target=work, name="stylespheres frame", daemon=True)
        self._thread.start()
        return {"RUNNING_MODAL"}
