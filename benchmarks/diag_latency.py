"""Where the browser time of one slider step goes: every hop stamped against one clock.

    .venv/bin/python benchmarks/diag_latency.py            # Lessons 1 (2-D) and 3 (3-D)
    .venv/bin/python benchmarks/diag_latency.py --steps 6 05_easing.ipynb

Run on demand (the suite does not run it). A JupyterLab over a temporary copy of the lessons
(``tests/browser/labserver.py``) and headless Chromium, as ``bench_browser.py``; three
processes are instrumented, all stamping the machine's wall clock in ms (the page's
``performance.timeOrigin + performance.now()``, the server's and the kernel's ``time.time()``):

- **page** (an init script): the keydown event; every kernel WebSocket frame, both ways,
  decoded (channel, message type, comm method, state keys, buffers); ipympl turning the image
  message into a blob (``URL.createObjectURL``); each ``toDataURL``; the ``drawImage`` of the
  decoded PNG onto ipympl's offscreen canvas and the one onto the canvas on screen; long tasks.
- **server** (a ``jupyter_server_config.py`` on ``JUPYTER_CONFIG_PATH``): a frame arriving from
  the page, a message arriving from the kernel, and the frame written back.
- **kernel** (an IPython startup file): ``dispatch_shell`` entered, the comm handler, status
  busy/idle, ``LivePanel.refresh`` and its ``update``, ``LiveCanvas.draw_changed`` (blit or
  full), the PNG encoding (``get_diff_image``), ``send_binary``, the IOPub thread's socket send,
  and every message a canvas gets from the page (``draw``, ``refresh``, ``resize``...).

Each step is one arrow key on one slider (right, then left, ...), after the page and kernel
have been quiet; events are grouped by step (from its keydown to the next). The table gives the
median of each hop over the steps, per explorer and over all, and counts what ipywidgets and
ipympl send per step (update messages, images, draw requests). ``--trace PATH`` also writes a
Chromium trace of the steps and prints what took each browser thread's time.

What it showed (2026-12-17, 40 steps of the first two explorers of Lessons 1 and 3, the machine
shared with two other sessions whose processes kept both cores busy): key to picture 160 ms
median. The hops outside the kernel's update/draw/PNG add up to about 25 ms (the page sends
one update per key press at once, the server relays in 1-2 ms each way, ipympl's front end
decodes and paints in about 10 ms); the kernel's update + draw + PNG take 115 ms of wall time
for 49 ms of its CPU: the rest of the step it waits for a core. ipywidgets sends one value per
key (no 'slide' + 'change' pair, nothing held back), the page asks for no second picture, and
headless Chromium's timers are not on the path (the picture is painted from the image's load
event).

Where the rest of a Lesson 5 step goes (2026-12-17, idle machine, ``--windowing`` as named):
the kernel's update + draw + PNG take about 45 ms of CPU, and Chromium's renderer about 90 ms
of its own (``contentVisibility``, JupyterLab's default; 115 ms with ``none``, the tests'
setting) between the key press and the picture, with the browser, GPU and Playwright
processes another 45 ms: about 180 ms of CPU for a 100 ms step on two cores, so each waits for
the others. The lesson's first explorer alone in a notebook of three cells cost the renderer 40 ms
a step against 90 in the lesson (``none`` both times; key to picture 62 ms against 89 ms).
In a Chromium trace of 24 steps the renderer's
compositing update (``PaintArtifactCompositor::Update``) ran 329 times at 4.1 ms median in
the lesson, against 92 times at 1.2 ms beside the explorer alone, and JupyterLab's scroll and
layout handlers forced 32,506 style and layout updates against 765. Hiding the lesson's other
cells (``display: none``) did not bring the renderer's share down, so the cost follows the
document JupyterLab holds rather than what is painted. ``full`` windowing (cells outside the
view detached from the page) makes the explorers' handles unreachable for the driver.
"""

from __future__ import annotations

import argparse
import itertools
import json
import os
import re
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BROWSER_TESTS = ROOT / "tests" / "browser"

KERNEL_STARTUP = r"""
import json as _json
import os as _os
import time as _time

_LOG = open(_os.environ["MOTIONLIB_DIAG_LOG"], "a", buffering=1)


def _stamp(what, **extra):
    record = {"t": _time.time() * 1e3, "cpu": _time.thread_time() * 1e3,
              "pcpu": _time.process_time() * 1e3, "src": "kernel"}
    _LOG.write(_json.dumps({**record, "what": what, **extra}) + "\n")


def _collected(phase, info):
    _stamp("gc_" + phase, generation=info["generation"])


def _install():
    import gc

    gc.callbacks.append(_collected)
    ip = get_ipython()  # noqa: F821
    kernel = getattr(ip, "kernel", None)
    if kernel is None:
        return
    dispatch = kernel.dispatch_shell

    async def dispatch_shell(msg, *args, **kwargs):
        _stamp("dispatch")
        return await dispatch(msg, *args, **kwargs)

    kernel.dispatch_shell = dispatch_shell
    handler = kernel.shell_handlers["comm_msg"]

    def comm_msg(stream, ident, msg):
        data = msg["content"].get("data", {})
        _stamp("comm_msg", method=data.get("method"), keys=sorted(data.get("state", {})),
               sent=msg["header"].get("date") and str(msg["header"]["date"]))
        try:
            return handler(stream, ident, msg)
        finally:
            _stamp("comm_done")

    kernel.shell_handlers["comm_msg"] = comm_msg
    publish = kernel._publish_status

    def publish_status(status, channel, parent=None):
        _stamp("status", state=status)
        return publish(status, channel, parent)

    kernel._publish_status = publish_status
    io_thread = kernel.iopub_socket.io_thread
    really_send = io_thread._really_send

    def _really_send(msg, *args, **kwargs):
        try:
            size = sum(memoryview(m).nbytes for m in msg)
        except Exception:
            size = -1
        _stamp("iopub_out", size=size)
        return really_send(msg, *args, **kwargs)

    io_thread._really_send = _really_send

    from ipykernel.comm.comm import BaseComm

    publish_msg = BaseComm.publish_msg

    def comm_publish(self, msg_type, data=None, metadata=None, buffers=None, **keys):
        data = data or {}
        _stamp("comm_send", method=data.get("method"), keys=sorted(data.get("state") or {}),
               nbuf=len(buffers or ()))
        return publish_msg(self, msg_type, data, metadata, buffers, **keys)

    BaseComm.publish_msg = comm_publish

    from ipympl.backend_nbagg import Canvas
    from motionlib.viz import _explorer, _live_canvas

    refresh = _explorer.LivePanel.refresh

    def panel_refresh(self, at_once=True):
        _stamp("refresh", at_once=at_once)
        if not getattr(self, "_diag_wrapped", False):
            update = self.update

            def timed_update(**values):
                try:
                    return update(**values)
                finally:
                    _stamp("update_done")

            self.update = timed_update
            self._diag_wrapped = True
        try:
            return refresh(self, at_once)
        finally:
            _stamp("refresh_done")

    _explorer.LivePanel.refresh = panel_refresh
    canvas = _live_canvas.LiveCanvas

    def wrap(owner, name, before=None, after=None):
        original = getattr(owner, name)

        def wrapped(self, *args, **kwargs):
            if before:
                _stamp(before)
            try:
                result = original(self, *args, **kwargs)
            finally:
                if after:
                    _stamp(after, kind=getattr(self, "last_draw", ""))
            return result

        setattr(owner, name, wrapped)

    wrap(canvas, "draw_changed", "draw_changed", "draw_changed_done")
    for part in ("_state", "_blit_possible", "_needed_in_front", "_paint", "_settle", "draw"):
        wrap(canvas, part, part, part + "_done")
    wrap(canvas, "handle_draw", "handle_draw")
    wrap(canvas, "get_diff_image", "png", "png_done")
    wrap(Canvas, "send_binary", "send_binary", "send_binary_done")
    message = Canvas._handle_message

    def handle_message(self, obj, content, buffers):
        _stamp("canvas_msg", type=content.get("type"))
        return message(self, obj, content, buffers)

    Canvas._handle_message = handle_message
    _stamp("installed")


_install()
"""

SERVER_CONFIG = r"""
import json as _json
import os as _os
import time as _time

from jupyter_server.services.kernels.connection import channels as _channels

_LOG = open(_os.environ["MOTIONLIB_DIAG_LOG"] + ".server", "a", buffering=1)


def _stamp(what, **extra):
    _LOG.write(_json.dumps({"t": _time.time() * 1e3, "src": "server", "what": what, **extra}) + "\n")


def _bytes(part):
    return part.bytes if hasattr(part, "bytes") else bytes(part)


_C = _channels.ZMQChannelsWebsocketConnection
_incoming = _C.handle_incoming_message
_outgoing = _C.handle_outgoing_message


def handle_incoming_message(self, incoming_msg):
    _stamp("ws_in", size=len(incoming_msg))
    return _incoming(self, incoming_msg)


def handle_outgoing_message(self, stream, outgoing_msg):
    msg_type = ""
    try:
        _, parts = self.session.feed_identities(outgoing_msg)
        msg_type = _json.loads(_bytes(parts[1])).get("msg_type", "")
    except Exception:
        pass
    size = sum(len(_bytes(p)) for p in outgoing_msg)
    _stamp("zmq_in", msg_type=msg_type, size=size)
    try:
        return _outgoing(self, stream, outgoing_msg)
    finally:
        _stamp("ws_out", msg_type=msg_type, size=size)


_C.handle_incoming_message = handle_incoming_message
_C.handle_outgoing_message = handle_outgoing_message
"""

PAGE_SCRIPT = r"""
(() => {
  const log = (window.__mlLog = []);
  const origin = performance.timeOrigin;
  const now = () => origin + performance.now();
  const text = new TextDecoder();
  window.__mlSockets = 0;
  function describe(channel, header, parent, content, nbuf, size) {
    const data = (content && content.data) || {};
    // ipympl's messages: {method: 'custom', content: {data: '{"type": ...}'}} from the kernel,
    // {method: 'custom', content: {type: ...}} from the page
    const custom = data.content || {};
    let kind = custom.type;
    if (typeof custom.data === 'string') {
      try { kind = JSON.parse(custom.data).type; } catch (e) { kind = '?'; }
    }
    return {channel, msg_type: header.msg_type, msg_id: header.msg_id,
            parent_id: parent && parent.msg_id, comm_id: content && content.comm_id,
            method: data.method, kind, keys: data.state ? Object.keys(data.state).sort() : undefined,
            state: content && content.execution_state, nbuf, size};
  }
  function parse(data) {
    try {
      if (typeof data === 'string') {
        const m = JSON.parse(data);
        return describe(m.channel, m.header, m.parent_header, m.content,
                        (m.buffers || []).length, data.length);
      }
      const buf = data instanceof ArrayBuffer ? data
        : ArrayBuffer.isView(data) ? data.buffer.slice(data.byteOffset, data.byteOffset + data.byteLength)
        : null;
      if (!buf) return {msg_type: 'unparsed'};
      const view = new DataView(buf);
      const n = Number(view.getBigUint64(0, true));
      const offsets = [];
      for (let i = 0; i < n; i++) offsets.push(Number(view.getBigUint64(8 * (i + 1), true)));
      const part = (i) => text.decode(new Uint8Array(buf, offsets[i], offsets[i + 1] - offsets[i]));
      return describe(part(0), JSON.parse(part(1)), JSON.parse(part(2) || '{}'),
                      JSON.parse(part(4)), n - 6, buf.byteLength);
    } catch (e) {
      return {msg_type: 'unparsed', error: String(e)};
    }
  }
  const Native = window.WebSocket;
  class Stamped extends Native {
    constructor(...args) {
      super(...args);
      window.__mlSockets += 1;
      this.addEventListener('message', (event) => {
        const t = now();
        log.push({t, src: 'page', what: 'ws_in', ...parse(event.data)});
      });
    }
    send(data) {
      log.push({t: now(), src: 'page', what: 'ws_out', ...parse(data)});
      return super.send(data);
    }
  }
  window.WebSocket = Stamped;
  document.addEventListener('keydown', (e) => log.push({t: now(), src: 'page', what: 'keydown', key: e.key}), true);
  const createObjectURL = URL.createObjectURL;
  URL.createObjectURL = function (...args) {
    log.push({t: now(), src: 'page', what: 'blob'});
    return createObjectURL.apply(this, args);
  };
  const toDataURL = HTMLCanvasElement.prototype.toDataURL;
  HTMLCanvasElement.prototype.toDataURL = function (...args) {
    const t = now();
    const result = toDataURL.apply(this, args);
    log.push({t, src: 'page', what: 'toDataURL', ms: now() - t, connected: this.isConnected,
              w: this.width, h: this.height});
    return result;
  };
  const drawImage = CanvasRenderingContext2D.prototype.drawImage;
  CanvasRenderingContext2D.prototype.drawImage = function (source, ...args) {
    const result = drawImage.call(this, source, ...args);
    const onScreen = this.canvas && this.canvas.isConnected;
    log.push({t: now(), src: 'page', what: onScreen ? 'paint' : 'offscreen',
              from: source && source.tagName});
    return result;
  };
  try {
    new PerformanceObserver((list) => {
      for (const entry of list.getEntries()) {
        log.push({t: origin + entry.startTime, src: 'page', what: 'longtask', ms: entry.duration});
      }
    }).observe({type: 'longtask', buffered: true});
  } catch (e) {}
})();
"""

#: A probe of the page's own timers while nothing else happens: setTimeout(0) and rAF.
TIMER_PROBE = """async () => {
  const timeouts = [], frames = [];
  for (let i = 0; i < 30; i++) {
    const t = performance.now();
    await new Promise((r) => setTimeout(r, 0));
    timeouts.push(performance.now() - t);
  }
  let last = await new Promise((r) => requestAnimationFrame(r));
  for (let i = 0; i < 30; i++) {
    const t = await new Promise((r) => requestAnimationFrame(r));
    frames.push(t - last);
    last = t;
  }
  const median = (a) => a.slice().sort((x, y) => x - y)[Math.floor(a.length / 2)];
  return {timeout0: median(timeouts), raf: median(frames)};
}"""


#: Clock ticks per second of /proc/<pid>/stat's CPU times.
_TICK = os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") else 100


def process_times() -> dict[int, tuple[str, int, float]]:
    """Every process on the machine: (kind, nice, CPU seconds so far); ``kind`` names the
    descendants of this process (kernel, server, chromium, driver), "other" the rest."""
    table = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            stat = Path(f"/proc/{entry}/stat").read_text()
            cmdline = Path(f"/proc/{entry}/cmdline").read_bytes().replace(b"\0", b" ").decode()
        except OSError:
            continue
        fields = stat[stat.rindex(")") + 2 :].split()
        ppid, utime, stime, nice = int(fields[1]), int(fields[11]), int(fields[12]), int(fields[16])
        table[int(entry)] = (ppid, cmdline, nice, (utime + stime) / _TICK)
    mine = {os.getpid()}
    grew = True
    while grew:
        grew = False
        for pid, (ppid, *_rest) in table.items():
            if ppid in mine and pid not in mine:
                mine.add(pid)
                grew = True
    out = {}
    for pid, (_ppid, cmdline, nice, cpu) in table.items():
        if pid == os.getpid():
            kind = "driver (this script)"
        elif pid not in mine:
            kind = "other sessions"
        elif "ipykernel" in cmdline:
            kind = "kernel"
        elif "jupyterlab" in cmdline or "jupyter-lab" in cmdline:
            kind = "server"
        elif "chrom" in cmdline:
            part = re.search(r"--type=([a-z-]+)", cmdline)
            kind = "chromium " + (part.group(1) if part else "browser")
        else:
            kind = "driver (this script)"  # Playwright's node driver
        out[pid] = (kind, nice, cpu)
    return out


#: Chromium's own accounts of the page's main thread (seconds so far).
PAGE_METRICS = ("TaskDuration", "ScriptDuration", "LayoutDuration", "RecalcStyleDuration")


def _page_metrics(cdp) -> dict[str, float]:
    found = {m["name"]: m["value"] for m in cdp.send("Performance.getMetrics")["metrics"]}
    return {name: value for name, value in found.items() if name.endswith("Duration")}


def cpu_between(before: dict, after: dict) -> dict[str, float]:
    """CPU ms each kind of process used between two ``process_times`` snapshots."""
    used: dict[str, float] = {}
    for pid, (kind, _nice, cpu) in after.items():
        start = before.get(pid, (kind, 0, 0.0))[2]
        used[kind] = used.get(kind, 0.0) + (cpu - start) * 1e3
    return used


TRACE_CATEGORIES = ["devtools.timeline", "disabled-by-default-devtools.timeline", "v8", "blink"]


def busiest(trace: dict, top: int = 12) -> str:
    """The trace events that took the most time on each Chromium thread, self time summed
    by name (a complete event's duration minus its children's)."""
    events = trace["traceEvents"] if isinstance(trace, dict) else trace
    names = {
        (e["pid"], e["tid"]): e["args"]["name"]
        for e in events
        if e.get("ph") == "M" and e.get("name") == "thread_name"
    }
    spans: dict[tuple, list] = {}
    for e in events:
        if e.get("ph") == "X" and "dur" in e:
            spans.setdefault((e["pid"], e["tid"]), []).append(e)
    lines = []
    for thread, items in spans.items():
        items.sort(key=lambda e: (e["ts"], -e["dur"]))
        own: dict[str, float] = {}
        stack: list[dict] = []
        for e in items:
            while stack and stack[-1]["ts"] + stack[-1]["dur"] <= e["ts"]:
                stack.pop()
            if stack:
                own[stack[-1]["name"]] = own.get(stack[-1]["name"], 0.0) - e["dur"]
            own[e["name"]] = own.get(e["name"], 0.0) + e["dur"]
            stack.append(e)
        total = sum(own.values()) / 1e3
        if total < 20:
            continue
        best = sorted(own.items(), key=lambda kv: -kv[1])[:top]
        lines.append(f"  {names.get(thread, thread)}: {total:.0f} ms in events; "
                     + ", ".join(f"{n} {d / 1e3:.0f}" for n, d in best))  # fmt: skip
    return "\n".join(lines)


def _first(events, what, after, before, **match):
    for e in events:
        if e["what"] == what and after <= e["t"] < before:
            if all(e.get(k) == v for k, v in match.items()):
                return e
    return None


def _last(events, what, after, before, **match):
    found = None
    for e in events:
        if e["what"] == what and after <= e["t"] < before:
            if all(e.get(k) == v for k, v in match.items()):
                found = e
    return found


#: The hops of a step, in order: (label, event name of its end, how to find it).
HOPS = [
    "key -> update frame leaves page",
    "page -> server (ws_in)",
    "server -> kernel dispatch_shell",
    "dispatch -> comm handler",
    "comm handler -> refresh (ipywidgets set_state, echo)",
    "update (our artists)",
    "draw (blit or full)",
    "PNG encode",
    "send_binary + IOPub thread send",
    "kernel -> server (image msg)",
    "server -> page (image frame)",
    "page frame -> ipympl blob (Lab + ipywidgets dispatch)",
    "blob -> PNG decoded on offscreen (toDataURL, decode)",
    "offscreen -> canvas on screen",
]


def analyse(events: list[dict], steps: list[dict]) -> list[dict]:
    """Per step: the time of each hop (ms) and counts of what was sent, from the merged log."""
    events = sorted(events, key=lambda e: e["t"])
    keys = [e for e in events if e["what"] == "keydown"]
    rows = []
    for i, key in enumerate(keys):
        t0 = key["t"]
        t1 = keys[i + 1]["t"] if i + 1 < len(keys) else float("inf")
        page = [e for e in events if e["src"] == "page" and t0 <= e["t"] < t1]
        kernel = [e for e in events if e["src"] == "kernel" and t0 <= e["t"] < t1]
        server = [e for e in events if e["src"] == "server" and t0 <= e["t"] < t1]
        update_out = _first(
            page, "ws_out", t0, t1, msg_type="comm_msg", method="update", channel="shell"
        )
        image_in = _first(page, "ws_in", t0, t1, msg_type="comm_msg", kind="binary")
        paint = _first(page, "paint", image_in["t"] if image_in else t0, t1)
        row = {
            "step": steps[i] if i < len(steps) else {},
            "total": (paint["t"] - t0) if paint else None,
            "updates_sent": sum(
                1 for e in page if e["what"] == "ws_out" and e.get("method") == "update"
            ),
            "update_keys": [
                e.get("keys") for e in page if e["what"] == "ws_out" and e.get("method") == "update"
            ],
            "images": sum(1 for e in page if e["what"] == "ws_in" and e.get("kind") == "binary"),
            "draw_requests": sum(
                1 for e in page if e["what"] == "ws_out" and e.get("kind") == "draw"
            ),
            "canvas_msgs": [e.get("type") for e in kernel if e["what"] == "canvas_msg"],
            "kernel_sends": [
                (e.get("method"), tuple(e.get("keys") or ()), e.get("nbuf"))
                for e in kernel
                if e["what"] == "comm_send"
            ],
            "draws": [e.get("kind") for e in kernel if e["what"] == "draw_changed_done"],
            "todataurl": [round(e["ms"], 1) for e in page if e["what"] == "toDataURL"],
            "longtasks": [round(e["ms"]) for e in page if e["what"] == "longtask"],
            "idle_in": None,
        }
        if update_out is None or image_in is None or paint is None:
            rows.append(row)
            continue
        ws_in = _first(server, "ws_in", update_out["t"], t1)
        dispatch = _first(kernel, "dispatch", update_out["t"], t1)
        comm = _first(kernel, "comm_msg", update_out["t"], t1, method="update")
        refresh = _first(kernel, "refresh", comm["t"] if comm else t0, t1)
        update_done = _first(kernel, "update_done", refresh["t"] if refresh else t0, t1)
        png = _first(kernel, "png", update_done["t"] if update_done else t0, t1)
        png_done = _first(kernel, "png_done", png["t"] if png else t0, t1)
        big_out = _first(kernel, "iopub_out", png_done["t"] if png_done else t0, t1)
        # the image: the largest iopub message after the PNG was encoded
        outs = [
            e for e in kernel if e["what"] == "iopub_out" and png_done and e["t"] >= png_done["t"]
        ]
        if outs:
            big_out = max(outs, key=lambda e: e["size"])
        zmq_in = None
        if big_out:
            candidates = [
                e
                for e in server
                if e["what"] == "zmq_in" and e["t"] >= big_out["t"] and e["msg_type"] == "comm_msg"
            ]
            zmq_in = max(candidates, key=lambda e: e["size"]) if candidates else None
        blob = _first(page, "blob", image_in["t"], t1)
        offscreen = _first(page, "offscreen", blob["t"] if blob else image_in["t"], t1)
        idle = _first(page, "ws_in", t0, t1, msg_type="status", state="idle")
        row["idle_in"] = (idle["t"] - t0) if idle else None
        stamps = [
            key,
            update_out,
            ws_in,
            dispatch,
            comm,
            refresh,
            update_done,
            png,
            png_done,
            big_out,
            zmq_in,
            image_in,
            blob,
            offscreen,
            paint,
        ]
        marks = [e and e["t"] for e in stamps]
        # the kernel's main thread: its own CPU time over a hop (the rest is waiting for a core)
        row["cpu_hops"] = [
            (b["cpu"] - a["cpu"])
            if a and b and "cpu" in a and "cpu" in b and "iopub_out" not in (a["what"], b["what"])
            else None
            for a, b in itertools.pairwise(stamps)
        ]
        if refresh and png_done and "cpu" in refresh:
            row["kernel_ms"] = (
                png_done["t"] - refresh["t"],
                png_done["cpu"] - refresh["cpu"],
                png_done["pcpu"] - refresh["pcpu"],
            )
        row["hops"] = [
            (b - a) if (a is not None and b is not None) else None
            for a, b in itertools.pairwise(marks)
        ]
        rows.append(row)
    return rows


def _median(values):
    values = [v for v in values if v is not None]
    return statistics.median(values) if values else float("nan")


def table(rows: list[dict], title: str) -> str:
    """The median of each hop over ``rows`` as a Markdown table."""
    complete = [r for r in rows if "hops" in r]
    lines = [f"### {title}: {len(complete)} steps of {len(rows)} complete", ""]
    lines += ["| hop | median ms | p90 ms | kernel CPU, median ms |", "|---|---:|---:|---:|"]
    for j, label in enumerate(HOPS):
        values = sorted(r["hops"][j] for r in complete if r["hops"][j] is not None)
        if not values:
            lines.append(f"| {label} | - | - | |")
            continue
        p90 = values[min(len(values) - 1, int(0.9 * (len(values) - 1) + 0.5))]
        cpu = [r["cpu_hops"][j] for r in complete if r.get("cpu_hops", [None] * 99)[j] is not None]
        cpu_text = f"{statistics.median(cpu):.1f}" if cpu else ""
        lines.append(f"| {label} | {statistics.median(values):.1f} | {p90:.1f} | {cpu_text} |")
    totals = sorted(r["total"] for r in complete)
    if totals:
        lines.append(f"| **key -> picture (sum)** | **{statistics.median(totals):.1f}** | "
                     f"{totals[min(len(totals) - 1, int(0.9 * (len(totals) - 1) + 0.5))]:.1f} | |")  # fmt: skip
    timed = [r["kernel_ms"] for r in complete if "kernel_ms" in r]
    if timed:
        wall, cpu, process = (_median(t[i] for t in timed) for i in range(3))
        lines.append(f"| (update + draw + PNG: wall / main-thread CPU / kernel CPU) | "
                     f"{wall:.1f} / {cpu:.1f} / {process:.1f} | | |")  # fmt: skip
    kinds = sorted({k for r in rows for k in r["step"].get("cpu", {})})
    if kinds:
        lines.append("")
        lines.append("CPU used from the key press to the picture (median ms per step; the")
        lines.append("picture's own wall time is the row above): " + ", ".join(
            f"{k} {_median(r['step']['cpu'].get(k, 0.0) for r in rows):.0f}" for k in kinds
        ))  # fmt: skip
        lines.append("")
    idle = _median(r["idle_in"] for r in complete)
    lines.append(f"| (key -> kernel idle status in page) | {idle:.1f} | | |")
    lines.append("")
    lines.append(
        "per step: update frames sent {}, images received {}, draw requests {}, "
        "toDataURL calls {}, long tasks (>50 ms) {}".format(
            _median(r["updates_sent"] for r in rows),
            _median(r["images"] for r in rows),
            _median(r["draw_requests"] for r in rows),
            _median(len(r["todataurl"]) for r in rows),
            sum(len(r["longtasks"]) for r in rows),
        )
    )
    durations = [ms for r in rows for ms in r["todataurl"]]
    if durations:
        lines.append(f"toDataURL: median {statistics.median(durations):.1f} ms per call")
    return "\n".join(lines)


def run(
    lessons: list[str],
    explorers: int,
    steps: int,
    out: Path | None,
    synthetic: bool = False,
    trace: Path | None = None,
    windowing: str | None = None,
) -> None:
    if str(BROWSER_TESTS) not in sys.path:
        sys.path.insert(0, str(BROWSER_TESTS))
    import labdriver
    import labserver

    all_rows: dict[str, list[dict]] = {}
    with tempfile.TemporaryDirectory(prefix="motionlib-diag-") as base:
        base_path = Path(base)
        log = base_path / "stamps.jsonl"
        startup = base_path / "ipython" / "profile_default" / "startup"
        startup.mkdir(parents=True)
        (startup / "00-motionlib-diag.py").write_text(KERNEL_STARTUP)
        extra = base_path / "extra-config"
        extra.mkdir()
        (extra / "jupyter_server_config.py").write_text(SERVER_CONFIG)
        env = {"MOTIONLIB_DIAG_LOG": str(log), "JUPYTER_CONFIG_PATH": str(extra)}
        with labserver.lab_and_browser(base_path, env, windowing) as (server, browser):
            for name in lessons:
                context, page = labdriver.new_page(browser, PAGE_SCRIPT)
                cdp = context.new_cdp_session(page)
                cdp.send("Performance.enable")
                labdriver.open_notebook(page, server.url(f"lessons/{name}"))
                labdriver.run_all(page, timeout=240)
                probe = page.evaluate(TIMER_PROBE)
                print(f"{name}: page timers while idle: setTimeout(0) "
                      f"{probe['timeout0']:.1f} ms, rAF interval {probe['raf']:.1f} ms")  # fmt: skip
                page.evaluate("window.__mlLog.length = 0")
                if trace:
                    browser.start_tracing(page=page, categories=TRACE_CATEGORIES)
                labdriver.settle(page, labdriver.explorers(page)[0], 0.3)
                before = process_times()
                time.sleep(2.0)
                idle = cpu_between(before, process_times())
                print(f"{name}: CPU while nothing happens (ms per s): " + ", ".join(
                    f"{k} {v / 2:.0f}" for k, v in sorted(idle.items())
                ))  # fmt: skip
                done = []
                for p, panel in enumerate(labdriver.explorers(page)[:explorers]):
                    panel.scroll_into_view_if_needed()
                    labdriver.wait_live_canvas(panel)
                    count = panel.locator(labdriver.SLIDER_HANDLE).count()
                    for k in range(steps):
                        s = k % count
                        labdriver.settle(page, panel, 0.3)
                        handle = panel.locator(labdriver.SLIDER_HANDLE).nth(s)
                        handle.scroll_into_view_if_needed()
                        handle.focus()
                        at_max = handle.get_attribute("aria-valuenow") == (
                            handle.get_attribute("aria-valuemax")
                        )
                        page.wait_for_timeout(150)
                        # the same timing as labdriver.press_and_time, with nothing but
                        # the key press and the wait for the picture between the CPU
                        # snapshots
                        panel.evaluate(labdriver._ARM, 20_000)
                        before = process_times()
                        metrics = _page_metrics(cdp)
                        key = "ArrowLeft" if at_max else "ArrowRight"
                        if synthetic:
                            handle.dispatch_event("keydown", {"key": key, "bubbles": True})
                        else:
                            page.keyboard.press(key)
                        pressed, drawn = page.evaluate("window.__mlArmed")
                        used = cpu_between(before, process_times())
                        if not drawn > pressed > 0:
                            raise AssertionError("no new picture within 20 s")
                        ms = drawn - pressed
                        for key, value in _page_metrics(cdp).items():
                            used["page " + key] = (value - metrics[key]) * 1e3
                        done.append({"explorer": p, "slider": s, "measured": ms, "cpu": used})
                    labdriver.settle(page, panel, 0.3)
                if trace:
                    trace_out = trace.with_suffix(f".{Path(name).stem}.json")
                    trace_out.write_bytes(browser.stop_tracing())
                    print(f"{name}: Chromium trace of the steps: {trace_out}")
                    print(busiest(json.loads(trace_out.read_text())))
                page_log = page.evaluate("window.__mlLog")
                sockets = page.evaluate("window.__mlSockets")
                context.close()
                time.sleep(0.5)
                events = list(page_log)
                for path in (log, Path(str(log) + ".server")):
                    if path.exists():
                        events += [json.loads(x) for x in path.read_text().splitlines()]
                seen_in = sum(1 for e in page_log if e["what"] == "ws_in")
                seen_kernel = sum(
                    1 for e in events if e["src"] == "kernel" and e["what"] == "iopub_out"
                )
                print(f"{name}: {sockets} WebSockets hooked; frames seen in the page "
                      f"{seen_in} (in), kernel IOPub sends logged {seen_kernel} "
                      "(whole run, both include Run All)")  # fmt: skip
                if out:
                    raw = out.with_suffix(f".{Path(name).stem}.events.json")
                    raw.write_text(json.dumps(sorted(events, key=lambda e: e["t"])))
                rows = analyse(events, done)
                all_rows[name] = rows
                by_explorer: dict[int, list[dict]] = {}
                for r in rows:
                    by_explorer.setdefault(r["step"].get("explorer", -1), []).append(r)
                for p, rs in sorted(by_explorer.items()):
                    print()
                    print(table(rs, f"{name} explorer {p}"))
    every = [r for rs in all_rows.values() for r in rs]
    print()
    print(table(every, "all steps"))
    if out:
        out.write_text(json.dumps(all_rows, indent=1, default=str))
        print(f"\nper-step records: {out}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "lessons", nargs="*", default=["01_interpolation.ipynb", "03_quaternions.ipynb"]
    )
    parser.add_argument("--explorers", type=int, default=2, help="explorers per lesson (first n)")
    parser.add_argument("--steps", type=int, default=10, help="key presses per explorer")
    parser.add_argument(
        "--synthetic",
        action="store_true",
        help="press the key with a keydown event dispatched in the page (no input command)",
    )
    parser.add_argument(
        "--trace", type=Path, default=None, help="write a Chromium trace of the steps (JSON)"
    )
    parser.add_argument("--out", type=Path, default=None, help="write per-step records (JSON)")
    parser.add_argument(
        "--windowing",
        default=None,
        choices=["none", "defer", "full", "contentVisibility"],
        help="the notebook's windowing mode (default: JupyterLab's own, as the benchmark)",
    )
    args = parser.parse_args(argv)
    run(
        args.lessons, args.explorers, args.steps, args.out, args.synthetic, args.trace,
        args.windowing,
    )  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
