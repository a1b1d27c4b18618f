"""What every Corrode operator shares: the target object, the mesh poll, and RunOperator, the
driver of the operators that run a model (compute_fields, simulate in operators.py).

From the UI a run goes on a worker thread polled by a modal timer (progress bar, header and
status text, Esc or right-click to cancel); from scripts and `blender -b` (execute) it runs in the
calling thread with the same read and write code. Either way the result is one undo step, and a
failed or cancelled run writes nothing. Heavy modules (numpy, corrode.sim) load on first use.
"""

import bpy

# Runs (FieldsRun, SeawaterRun, AtmosphericRun) that modal operators are polling (the panels show
# them). Mutated in place, never rebound: operators.active_runs is this list.
active_runs = []


def target_object(context):
    obj = getattr(context, "object", None) or context.active_object
    return obj


def mesh_poll(context):
    obj = target_object(context)
    return obj is not None and obj.type == 'MESH'


def remove_active_item(settings, items_name, index_name):
    """Remove the selected item of one of the object's lists (currents, partners) and keep the
    selection on its neighbour."""
    items = getattr(settings, items_name)
    index = min(getattr(settings, index_name), len(items) - 1)
    items.remove(index)
    setattr(settings, index_name, max(0, min(index, len(items) - 1)))


def conclude(operator, context, run, what):
    """Report a finished run and write it; returns the operator's result set, or None when the
    run was written (the caller then reports what it wrote)."""
    from ..blender import mesh_io

    if run.cancelled or run.cancel_requested:
        operator.report({'WARNING'}, f"Corrode: {what} was cancelled; nothing was written")
        return {'CANCELLED'}
    if run.error is not None:
        if run.error_detail:
            print(run.error_detail)
        operator.report({'ERROR'}, f"Corrode: {what} failed: {run.error}")
        return {'CANCELLED'}
    try:
        run.written = run.commit(bpy.data.objects)
    except (mesh_io.MeshError, OSError, RuntimeError) as exc:
        operator.report({'ERROR'}, f"Corrode: {exc}")
        return {'CANCELLED'}
    obj = bpy.data.objects.get(run.object_name)
    if obj is not None:  # an operator's run is full quality (Live Preview marks its previews)
        from ..blender import result_quality
        result_quality.mark(obj, run.kind, result_quality.FINAL)
    return None


class RunOperator:
    """The shared driver of a run operator: execute() runs in the calling thread (scripts,
    `blender -b`); invoke() runs on a worker thread polled by a modal timer, with the progress
    bar, header and status text, Esc or right-click to cancel. Subclasses give `what` (for
    messages), prepare_run(context) -> run or None, and finished(context, run) -> result set."""

    bl_options = {'REGISTER', 'UNDO'}
    what = "the run"

    _run = None
    _thread = None
    _timer = None
    _area = None
    _workspace = None

    @classmethod
    def poll(cls, context):
        return mesh_poll(context)

    def _finish(self, context, run):
        result = conclude(self, context, run, self.what)
        return result if result is not None else self.finished(context, run)

    def execute(self, context):
        run = self.prepare_run(context)
        if run is None:
            return {'CANCELLED'}
        wm = context.window_manager
        wm.progress_begin(0, 1000)
        run.progress_hook = lambda fraction, stage: wm.progress_update(
            int(max(0.0, min(1.0, fraction)) * 1000))
        try:
            run.run()
        finally:
            wm.progress_end()
        return self._finish(context, run)

    def invoke(self, context, event):
        if context.window is None:
            return self.execute(context)
        run = self.prepare_run(context)
        if run is None:
            return {'CANCELLED'}
        self._run = run
        self._area = context.area
        self._workspace = context.workspace
        wm = context.window_manager
        wm.progress_begin(0, 1000)
        self._timer = wm.event_timer_add(0.1, window=context.window)
        self._thread = run.start_thread()
        active_runs.append(run)
        wm.modal_handler_add(self)
        self._show_status("starting", 0.0)
        return {'RUNNING_MODAL'}

    def modal(self, context, event):
        run = self._run
        if event.type in {'ESC', 'RIGHTMOUSE'} and event.value == 'PRESS':
            run.cancel()
            self._show_status("cancelling", run.fraction)
            return {'RUNNING_MODAL'}
        if event.type == 'TIMER':
            if run.done:
                self._thread.join()
                self._cleanup(context)
                return self._finish(context, run)
            context.window_manager.progress_update(int(max(0.0, min(1.0, run.fraction)) * 1000))
            self._show_status(run.stage, run.fraction)
        return {'PASS_THROUGH'}

    def cancel(self, context):
        # Blender ends the operator (file load, window closed): stop the worker, write nothing.
        if self._run is not None:
            self._run.cancel()
            if self._thread is not None:
                self._thread.join(timeout=10.0)
        self._cleanup(context)

    def _show_status(self, stage, fraction):
        text = f"Corrode: {stage} {fraction * 100:.0f}%   (Esc or right-click to cancel)"
        if self._area is not None:
            try:
                self._area.header_text_set(text)
                self._area.tag_redraw()  # the sidebar shows the stage too
            except ReferenceError:
                self._area = None
        if self._workspace is not None and hasattr(self._workspace, "status_text_set"):
            try:
                self._workspace.status_text_set(text)
            except ReferenceError:
                self._workspace = None

    def _cleanup(self, context):
        if self._run in active_runs:
            active_runs.remove(self._run)
        wm = context.window_manager
        if self._timer is not None:
            wm.event_timer_remove(self._timer)
            self._timer = None
        wm.progress_end()
        for target, method in ((self._area, "header_text_set"), (self._workspace, "status_text_set")):
            if target is not None and hasattr(target, method):
                try:
                    getattr(target, method)(None)
                except ReferenceError:
                    pass
        if self._area is not None:
            try:
                self._area.tag_redraw()
            except ReferenceError:
                pass
