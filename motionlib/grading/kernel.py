"""A student's kernel, seen from the grader: start it in the sandbox, run code, stop it.

The grader speaks the Jupyter messaging protocol itself (``jupyter_client.session.Session`` over
zmq ``ipc`` sockets), so that it controls every byte it accepts: message sizes are capped by zmq
(``MAXMSGSIZE``), printed output is counted against a budget per notebook, every wait has a
deadline, and a kernel that dies, hangs or floods is killed and reported as :class:`KernelLost`.
Nothing from the kernel is executed or unpickled here.
"""

from __future__ import annotations

import json
import os
import secrets
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import zmq
from jupyter_client.session import Session

import motionlib

from . import library, privacy, student
from .clock import Stopwatch, backstop

#: Largest message accepted from a kernel on any socket (bytes); zmq drops larger ones.
MAX_MESSAGE = 24 << 20
#: Seconds a kernel gets to stop after an interrupt before it is killed.
GRACE = 2.0
LAUNCHER = Path(__file__).with_name("sandbox.py")
#: The uids kernels run under: ``UID_BASE`` to ``UID_BASE + UID_COUNT - 1``.
UID_BASE = 61000
UID_COUNT = 3000


@dataclass(frozen=True)
class Limits:
    """What one submission may use. Times in seconds, sizes in MB/KB as named."""

    call_timeout: float = 10.0  # wall time of one function call, and of one cell
    notebook_timeout: float = 300.0  # wall time of a whole notebook, restarts included
    memory_mb: int = 2048  # address space of the kernel (RLIMIT_AS)
    file_size_mb: int = 16  # largest file it may write (RLIMIT_FSIZE)
    disk_mb: int = 64  # size of its work folder and of its /tmp (jail)
    processes: int = 64  # processes and threads of its uid (RLIMIT_NPROC, jail)
    output_kb: int = 1024  # printed output of the whole notebook
    startup_timeout: float = 60.0  # for the kernel to answer its first request
    max_restarts: int = 6  # kernel restarts per notebook before giving up
    max_messages: int = 20_000  # messages taken from the kernels of one notebook
    max_traffic_mb: int = 64  # bytes of those messages, results included
    max_cells: int = 1_000  # code cells run (and run again after a restart) per kernel

    def rlimits(self) -> dict[str, int]:
        cpu = int(self.notebook_timeout) + 1
        return {
            "cpu": cpu,
            "memory": self.memory_mb << 20,
            "fsize": self.file_size_mb << 20,
            "disk": self.disk_mb << 20,
            "nproc": self.processes,
        }


class KernelLost(Exception):
    """The kernel died, hung after an interrupt, or broke a limit; it has been stopped."""


class GiveUp(KernelLost):
    """The submission used up a budget of the whole notebook: no restart, keep what it earned."""


class SandboxUnavailable(RuntimeError):
    """No sandbox the grader accepts can start here; the message says what is missing."""


class OutputBudget:
    """Printed output of one kernel run, and messages of all the notebook's kernels.

    ``used`` (printed bytes) restarts with each kernel; ``messages`` and ``traffic`` (every
    message taken from a kernel, results included) count for the whole notebook, so that the
    grader's own cost per submission is bounded whatever the kernels do.
    """

    def __init__(self, limit: int, max_messages: int = 20_000, max_traffic: int = 64 << 20) -> None:
        self.limit = limit
        self.used = 0
        self.max_messages = max_messages
        self.max_traffic = max_traffic
        self.messages = 0
        self.traffic = 0

    def spend(self, amount: int) -> None:
        self.used += amount
        if self.used > self.limit:
            raise KernelLost(f"printed more than {self.limit // 1024} KB of output")

    def receive(self, size: int) -> None:
        """Count one message of ``size`` bytes; :class:`GiveUp` past either cap."""
        self.messages += 1
        self.traffic += size
        if self.messages > self.max_messages:
            raise GiveUp(
                f"the notebook's kernels sent more than {self.max_messages:,} messages; "
                "grading stopped there"
            )
        if self.traffic > self.max_traffic:
            raise GiveUp(
                f"the notebook's kernels sent more than {self.max_traffic >> 20} MB; "
                "grading stopped there"
            )


@dataclass
class Reply:
    """How one ``execute_request`` ended."""

    status: str  # "ok", "error" or "aborted"
    ename: str = ""
    evalue: str = ""
    timed_out: bool = False
    stdout: str = ""  # the first 64 KB printed by this request (for the cell report and tests)


# ------------------------------------------------------------------ the sandbox


class UidPool:
    """Unused uids for sandboxed kernels, one per kernel start, never one with a live process.

    The range has no users on Debian and Ubuntu; each grader starts at a random place in it,
    so that two graders running at once are unlikely to hand out the same uid.
    """

    def __init__(self, base: int = UID_BASE, size: int = UID_COUNT) -> None:
        self.base, self.size = base, size
        self.next = secrets.randbelow(size)
        self.lock = threading.Lock()

    def acquire(self) -> int:
        with self.lock:
            busy = _live_uids()
            for _ in range(self.size):
                uid = self.base + self.next
                self.next = (self.next + 1) % self.size
                if uid not in busy:
                    return uid
        raise RuntimeError("no free uid for a sandboxed kernel")


def _live_uids() -> set[int]:
    uids = set()
    for entry in os.scandir("/proc"):
        if entry.name.isdigit():
            try:
                uids.add(entry.stat().st_uid)
            except OSError:
                pass
    return uids


def _jail_binds() -> list[str]:
    """What the kernel must read: Python, its packages, motionlib; nothing else of the host.

    Besides the interpreter's prefixes, every ``site-packages`` folder on ``sys.path`` (a
    virtualenv may add another one with a ``.pth`` file); never the current folder or a
    checkout on ``sys.path``, which may hold the solutions.
    """
    package = Path(motionlib.__file__).resolve().parent
    candidates = [
        "/usr",
        "/etc/ld.so.cache",
        "/etc/localtime",
        "/etc/alternatives",
        "/etc/mime.types",
        "/etc/fonts",
        sys.base_prefix,
        sys.prefix,
        os.path.realpath(sys.executable),
        str(package),
    ]
    candidates += [p for p in sys.path if p and Path(p).name in ("site-packages", "dist-packages")]
    binds: list[str] = []
    for path in candidates:
        real = os.path.realpath(path)
        for p in {path, real}:
            if os.path.exists(p) and not any(p == b or p.startswith(b + "/") for b in binds):
                binds.append(p)
    return sorted(binds, key=lambda p: (p.count("/"), p))


def _warm_caches() -> dict[str, str]:
    """Files each kernel's home starts with: matplotlib's font list, which takes a second to
    rebuild in every fresh kernel otherwise (it names font files only, nothing secret)."""
    places = [os.environ.get("MPLCONFIGDIR", ""), "~/.cache/matplotlib", "~/.config/matplotlib"]
    for place in places:
        if not place:
            continue
        for path in sorted(Path(place).expanduser().glob("fontlist-v*.json")):
            try:
                text = path.read_text()
            except OSError:
                continue
            if len(text) < 2_000_000:
                return {f".config/matplotlib/{path.name}": text}
    return {}


def kernel_env(home: str, tmp: str) -> dict[str, str]:
    """The kernel's whole environment: nothing of the grader's, no secrets."""
    return {
        "PATH": "/usr/local/bin:/usr/bin:/bin",
        "HOME": home,
        "TMPDIR": tmp,
        "LANG": "C.UTF-8",
        "LC_ALL": "C.UTF-8",
        "MPLBACKEND": "Agg",
        "MPLCONFIGDIR": f"{home}/.config/matplotlib",
        "IPYTHONDIR": f"{home}/.ipython",
        "JUPYTER_CONFIG_DIR": f"{home}/.jupyter",
        "JUPYTER_DATA_DIR": f"{home}/.local/share/jupyter",
        "JUPYTER_RUNTIME_DIR": f"{home}/.local/share/jupyter/runtime",
        "JUPYTER_PLATFORM_DIRS": "1",
        "PYTHONDONTWRITEBYTECODE": "1",
        "PYTHONNOUSERSITE": "1",
        "PYDEVD_DISABLE_FILE_VALIDATION": "1",
        "OPENBLAS_NUM_THREADS": "1",
        "OMP_NUM_THREADS": "1",
        "MKL_NUM_THREADS": "1",
        student.GRADING_ENV: "1",
    }


@dataclass
class Launched:
    """A kernel process the sandbox started."""

    process: subprocess.Popen
    pid: int  # the pid to signal: jail init (host pid) or the plain kernel
    sockets: str  # path prefix of the kernel's ipc sockets, as the grader reaches them
    connection: str  # the connection file, deleted once the kernel has started
    log: Path
    scratch: Path | None  # uid and plain modes: the kernel's folder, removed at the end
    uid: int | None = None  # jail and uid modes: the kernel's own uid
    main: int | None = None  # host pid of the kernel's process (its main thread), if known


class Sandbox:
    """Starts kernels in the strongest sandbox this machine allows, never one that runs them as
    the grader's root.

    ``jail`` (namespaces and a private filesystem: as root, or as a normal user inside a user
    namespace), ``uid`` (root without namespaces: a separate uid only) or ``plain`` (rlimits
    only, the grader's own uid; only when asked for by name); see
    :mod:`motionlib.grading.sandbox`. ``auto`` tries ``jail`` then, as root, ``uid``, with a
    probe kernel for each, and raises :class:`SandboxUnavailable` when none starts.
    """

    HOME = "/home/student"
    IPC = "/ipc"
    MODES = ("auto", "jail", "uid", "plain")
    #: The kernel's uid inside a user namespace (it is the instructor's own uid outside).
    USERNS_UID = 1000

    def __init__(self, limits: Limits, mode: str = "auto", uid_base: int = UID_BASE) -> None:
        if mode not in self.MODES:
            raise ValueError(f"sandbox mode must be one of {', '.join(self.MODES)}; got {mode!r}.")
        root = os.geteuid() == 0
        if mode == "uid" and not root:
            raise SandboxUnavailable(
                "the uid sandbox needs root; use --sandbox jail (a user namespace) or plain"
            )
        self.limits = limits
        self.userns = not root  # a normal user's jail lives in a user namespace
        self.scratch = Path(tempfile.mkdtemp(prefix="motionlib-grade-"))
        os.chmod(self.scratch, 0o711)  # kernels of the uid mode may enter their own folder only
        self.uids = UidPool(uid_base)
        self.files = _warm_caches()
        self.libraries: dict[tuple[str, ...], Path] = {}
        self.lock = threading.Lock()
        candidates = {"auto": ["jail", "uid"] if root else ["jail"]}.get(mode, [mode])
        failures = []
        for candidate in candidates:
            self.mode = candidate
            problem = None if candidate == "plain" else self._probe()
            if problem is None:
                break
            failures.append(f"the {candidate} sandbox cannot start: {problem}")
        else:
            self.close()
            if mode == "auto":
                raise SandboxUnavailable(_refusal(root, failures))
            raise SandboxUnavailable(f"the {mode} sandbox does not work here: {problem}")
        notes = {
            "jail": "in a user namespace: outside the jail the kernel has your uid"
            if self.userns
            else "",
            "uid": "separate uid and rlimits, but no private filesystem or network",
            "plain": "rlimits only: the kernel runs as the grader's own user"
            + (" (root!)" if root else ""),
        }
        self.reason = "; ".join([*failures, notes[self.mode]]).strip("; ")

    def close(self) -> None:
        shutil.rmtree(self.scratch, ignore_errors=True)

    def _probe(self) -> str | None:
        """Start a short Python in this mode; None if it works, else what went wrong."""
        argv = [sys.executable, "-c", "import numpy, ipykernel, motionlib.grading"]
        uid, scratch, home, _ = self._prepare()
        log = self.scratch / f"probe-{secrets.token_hex(4)}.log"
        try:
            process, line = self._start(argv, {}, home, uid, log)
            code = process.wait(timeout=backstop(self.limits.startup_timeout))
        except Exception as exc:
            return f"{type(exc).__name__}: {exc}"
        finally:
            if scratch is not None:
                shutil.rmtree(scratch, ignore_errors=True)
        try:
            said = log.read_text(errors="replace").strip().splitlines()
            log.unlink()
        except OSError:
            said = []
        if not line.startswith("ready") or code != 0:
            detail = line.removeprefix("error ") if line.startswith("error") else ""
            detail = detail or (said[-1][:300] if said else "")
            return f"{detail or 'no answer'} (exit status {code})"
        return None

    def require_private(self, tops: list[Path]) -> None:
        """In ``uid`` mode, prove as a kernel's uid that nothing under ``tops`` can be opened
        (:mod:`motionlib.grading.privacy`); :class:`SandboxUnavailable` naming the path if it
        can. The other modes do not need it: the jail's kernel does not see the host's files,
        and ``plain`` is the instructor's own choice."""
        if self.mode != "uid":
            return
        tried = privacy.paths_to_try(tops)
        if not tried:
            return
        uid, scratch, home, _ = self._prepare()
        assert uid is not None and scratch is not None
        try:
            listing = privacy.write_list(Path(home), tried)
            os.chown(listing, uid, uid)
            argv = [sys.executable, "-I", "-S", "-c", privacy.PROBE, listing.name]
            process, _ = self._start(argv, {}, home, uid)
            code = process.wait(timeout=backstop(self.limits.startup_timeout))
            answer = Path(home) / "found.txt"
            if code != 0 or not answer.is_file():
                raise SandboxUnavailable(
                    f"the uid sandbox could not prove that its kernels cannot read the "
                    f"solutions (the probe exited with status {code})"
                )
            found = [line for line in answer.read_text().splitlines() if line]
        finally:
            kill_uid(uid)
            shutil.rmtree(scratch, ignore_errors=True)
        message = privacy.refusal(found, {path: top for _, path, top in tried}, uid)
        if message:
            raise SandboxUnavailable(message)

    def library(self, modules: tuple[str, ...]) -> Path:
        """The filtered copy of motionlib that a kernel allowed ``modules`` sees (jail)."""
        with self.lock:
            if modules not in self.libraries:
                folder = self.scratch / f"library-{len(self.libraries)}"
                self.libraries[modules] = library.filtered_copy(folder, modules)
            return self.libraries[modules]

    def _prepare(self) -> tuple[int | None, Path | None, str, str]:
        """uid, host folder, home and ipc folder of a new kernel (created outside the jail)."""
        if self.mode == "jail":
            uid = self.USERNS_UID if self.userns else self.uids.acquire()
            return uid, None, self.HOME, self.IPC
        uid = self.uids.acquire() if self.mode == "uid" else None
        scratch = Path(tempfile.mkdtemp(prefix="kernel-", dir=self.scratch))
        home, ipc = scratch / "home", scratch / "ipc"
        for folder in (home, home / "tmp", ipc):
            folder.mkdir(mode=0o700)
        for name, text in self.files.items():
            path = home / name
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text)
        if uid is not None:
            for path in (scratch, *scratch.rglob("*")):
                os.chown(path, uid, uid)
        return uid, scratch, str(home), str(ipc)

    def _config(
        self,
        argv: list[str],
        connection: dict[str, Any],
        home: str,
        uid: int | None,
        modules: tuple[str, ...] | None = None,
    ) -> dict:
        config: dict[str, Any] = {
            "mode": self.mode,
            "argv": argv,
            "limits": self.limits.rlimits(),
            "connection": connection,
            "home": home,
            "ipc": self.IPC,
            "uid": uid,
            "gid": uid,
            "userns": self.userns,
        }
        if self.mode == "jail":
            root = self.scratch / "root"
            root.mkdir(exist_ok=True)
            config.update(root=str(root), binds=_jail_binds(), env=kernel_env(home, "/tmp"))
            config["files"] = self.files
            if modules is not None:  # only the allowed parts of motionlib, over the real one
                config["overlays"] = [[str(self.library(modules)), str(library.PACKAGE)]]
        else:
            config["env"] = kernel_env(home, home + "/tmp")
        if self.mode == "plain":
            config["limits"]["nproc"] = 0  # the instructor's own uid: see docs/grading.md
        return config

    def _start(
        self,
        argv: list[str],
        connection: dict[str, Any],
        home: str,
        uid: int | None,
        log: Path | None = None,
        modules: tuple[str, ...] | None = None,
    ) -> tuple[subprocess.Popen, str]:
        config = self._config(argv, connection, home, uid, modules)
        fd, path = tempfile.mkstemp(prefix="launch-", suffix=".json", dir=self.scratch)
        with os.fdopen(fd, "w") as file:
            json.dump(config, file)
        stderr = open(log, "ab") if log else subprocess.DEVNULL
        try:
            process = subprocess.Popen(
                [sys.executable, "-I", "-S", str(LAUNCHER), path],
                stdin=subprocess.DEVNULL,
                stdout=subprocess.PIPE,
                stderr=stderr,
                env={"PATH": "/usr/bin:/bin"},
                close_fds=True,
            )
        finally:
            if log:
                stderr.close()
        line = _read_line(process, backstop(self.limits.startup_timeout))
        return process, line

    def launch(self, connection: dict[str, Any], modules: tuple[str, ...] = ()) -> Launched:
        """Start a kernel whose sockets are described by ``connection`` (ip is a path prefix).

        ``modules`` are the motionlib subpackages the kernel may import (see
        :mod:`motionlib.grading.library`); ``motionlib.grading`` is always there.
        """
        modules = library.allowed(modules)
        log = self.scratch / f"kernel-{secrets.token_hex(4)}.log"
        uid, scratch, home, ipc = self._prepare()
        connection = {**connection, "ip": f"{ipc}/k"}
        connection_file = f"{ipc}/kernel.json"
        if self.mode != "jail":  # the jail's init writes it inside the jail
            fd = os.open(connection_file, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
            with os.fdopen(fd, "w") as file:
                json.dump(connection, file)
            if uid is not None:
                os.chown(connection_file, uid, uid)
        argv = [
            sys.executable, "-m", "motionlib.grading.restricted", ",".join(modules),
            "-f", connection_file,
            "--HistoryManager.enabled=False", "--IPKernelApp.log_level=ERROR",
        ]  # fmt: skip
        process, line = self._start(argv, connection, home, uid, log, modules)
        words = line.split()
        if len(words) != 2 or words[0] != "ready" or not words[1].isdigit():
            _stop(process)
            if scratch is not None:
                shutil.rmtree(scratch, ignore_errors=True)
            raise RuntimeError(f"the sandbox did not start a kernel: {line or 'no answer'}")
        pid = int(words[1])
        if self.mode == "jail":
            prefix = f"/proc/{pid}/root{ipc}/k"
            connection_file = f"/proc/{pid}/root{connection_file}"
            main = _child_of(pid)
        else:
            prefix = connection["ip"]
            main = pid
        return Launched(process, pid, prefix, connection_file, log, scratch, uid, main)


def _child_of(pid: int) -> int | None:
    """The first child of ``pid`` (the jail's kernel, child of its init), if it can be found."""
    try:
        with open(f"/proc/{pid}/task/{pid}/children") as file:
            words = file.read().split()
        if words:
            return int(words[0])
    except (OSError, ValueError):
        pass
    for entry in os.scandir("/proc"):
        if entry.name.isdigit():
            try:
                with open(f"/proc/{entry.name}/stat") as file:
                    fields = file.read().rsplit(")", 1)[1].split()
                if int(fields[1]) == pid:
                    return int(entry.name)
            except (OSError, IndexError, ValueError):
                pass
    return None


def _capabilities() -> int:
    """The grader's effective capabilities (a bit mask; 0 if unknown)."""
    try:
        with open("/proc/self/status") as file:
            for line in file:
                if line.startswith("CapEff:"):
                    return int(line.split()[1], 16)
    except (OSError, ValueError):
        pass
    return 0


def _userns_off() -> str:
    """Why unprivileged user namespaces are off here, or '' if nothing says they are."""
    for path, off in (
        ("/proc/sys/user/max_user_namespaces", "0"),
        ("/proc/sys/kernel/unprivileged_userns_clone", "0"),
        ("/proc/sys/kernel/apparmor_restrict_unprivileged_userns", "1"),
    ):
        try:
            if Path(path).read_text().strip() == off:
                return f"user namespaces are off ({path} is {off})"
        except OSError:
            pass
    return ""


def _refusal(root: bool, failures: list[str]) -> str:
    """Why ``auto`` refuses to grade, and what would make it work."""
    if root:
        caps = _capabilities()
        missing = [
            name
            for bit, name in ((21, "CAP_SYS_ADMIN"), (7, "CAP_SETUID"), (6, "CAP_SETGID"))
            if not caps >> bit & 1
        ]
        needs = (
            f"; the grader lacks {', '.join(missing)} (the jail needs CAP_SYS_ADMIN, the uid "
            "sandbox CAP_SETUID and CAP_SETGID)"
            if missing
            else ""
        )
        return (
            "refusing to grade: no sandbox can keep student code from running as root ("
            + "; ".join(failures)
            + needs
            + "). Give the grader those capabilities (e.g. docker run --cap-add SYS_ADMIN), "
            "make Python readable by other users for the uid sandbox, or pass --sandbox plain "
            "to run student code as root knowingly."
        )
    off = _userns_off()
    return (
        "refusing to grade: the jail (a user namespace) cannot start ("
        + "; ".join(failures)
        + (f"; {off}" if off else "")
        + "). Allow unprivileged user namespaces, grade as root, or pass --sandbox plain to "
        "run student code as your own user knowingly."
    )


def kill_uid(uid: int) -> None:
    """SIGKILL every process of ``uid`` (a kernel's own uid: whatever it started, detached)."""
    for _ in range(3):
        found = False
        for entry in os.scandir("/proc"):
            if not entry.name.isdigit():
                continue
            try:
                if entry.stat().st_uid == uid:
                    os.kill(int(entry.name), signal.SIGKILL)
                    found = True
            except OSError:
                pass
        if not found:
            return
        time.sleep(0.05)


def _read_line(process: subprocess.Popen, timeout: float) -> str:
    """The launcher's first line of output, waiting at most ``timeout`` seconds."""
    assert process.stdout is not None
    result: list[bytes] = []
    reader = threading.Thread(target=lambda: result.append(process.stdout.readline(200)))
    reader.daemon = True
    reader.start()
    reader.join(timeout)
    return result[0].decode("ascii", "replace").strip() if result else ""


def _stop(process: subprocess.Popen) -> None:
    try:
        process.kill()
        process.wait(timeout=10)
    except (OSError, subprocess.TimeoutExpired):
        pass


def death_reason(code: int | None, limits: Limits) -> str:
    """What an exit status of the kernel (or of the jail's init) means, in words."""
    if code is None:
        return "the kernel stopped answering"
    if code > 128:
        number = code - 128
        if number == signal.SIGSEGV:
            return "the kernel crashed (segmentation fault)"
        if number == signal.SIGXCPU:
            return f"the kernel used more than {limits.notebook_timeout:g} s of CPU time"
        if number == signal.SIGKILL:
            return "the kernel was killed"
        try:
            name = signal.Signals(number).name
        except ValueError:
            name = f"signal {number}"
        return f"the kernel died ({name})"
    return f"the kernel exited (status {code})"


# ------------------------------------------------------------------ the client


class Kernel:
    """One running kernel of one submission.

    Its clocks charge the kernel's own time, not the time a busy machine kept it waiting for a
    CPU (:mod:`motionlib.grading.clock`).
    """

    def __init__(
        self, sandbox: Sandbox, budget: OutputBudget, modules: tuple[str, ...] = ()
    ) -> None:
        self.sandbox = sandbox
        self.limits = sandbox.limits
        self.budget = budget
        self.modules = modules
        self.session = Session(key=secrets.token_hex(32).encode(), signature_scheme="hmac-sha256")
        self.session.username = "grader"
        self.context = zmq.Context()
        self.launched: Launched | None = None
        self.sockets: dict[str, zmq.Socket] = {}
        self.monitors: list[zmq.Socket] = []
        self.life: Stopwatch | None = None
        self.final_starved = 0.0

    def starved(self) -> float:
        """Seconds this kernel has waited for a CPU since it started (kept after it stopped)."""
        if self.launched is None or self.life is None:
            return self.final_starved
        return self.life.starved()

    def start(self) -> None:
        """Launch the kernel and wait until it answers on its shell and iopub sockets."""
        connection = {
            "transport": "ipc", "shell_port": 1, "iopub_port": 2, "stdin_port": 3,
            "control_port": 4, "hb_port": 5, "key": self.session.key.decode(),
            "signature_scheme": "hmac-sha256", "kernel_name": "",
        }  # fmt: skip
        self.launched = self.sandbox.launch(connection, self.modules)
        self.life = Stopwatch(self.launched.main)
        prefix = self.launched.sockets
        for name, kind, port in (
            ("shell", zmq.DEALER, 1),
            ("iopub", zmq.SUB, 2),
            ("control", zmq.DEALER, 4),
        ):
            socket = self.context.socket(kind)
            socket.setsockopt(zmq.LINGER, 0)
            socket.setsockopt(zmq.MAXMSGSIZE, MAX_MESSAGE)
            if kind == zmq.SUB:
                socket.setsockopt(zmq.SUBSCRIBE, b"")
            socket.connect(f"ipc://{prefix}-{port}")
            self.sockets[name] = socket
        self.poller = zmq.Poller()
        self.poller.register(self.sockets["shell"], zmq.POLLIN)
        self.poller.register(self.sockets["iopub"], zmq.POLLIN)
        # zmq drops a connection that carries a message over MAXMSGSIZE, silently: watch for it.
        self.monitors = [
            self.sockets[name].get_monitor_socket(zmq.EVENT_DISCONNECTED)
            for name in ("shell", "iopub")
        ]
        for monitor in self.monitors:
            self.poller.register(monitor, zmq.POLLIN)
        self._wait_ready()
        try:
            os.unlink(self.launched.connection)
        except OSError:
            pass

    def _wait_ready(self) -> None:
        watch = Stopwatch(self.launched.main if self.launched else None)
        replied = heard = False
        next_request = 0.0
        while not (replied and heard):
            now = time.monotonic()
            if watch.over(self.limits.startup_timeout):
                self.kill()
                raise RuntimeError(
                    f"the kernel did not start within {self.limits.startup_timeout:g} s"
                )
            self._check_alive()
            if now >= next_request:
                self.session.send(self.sockets["shell"], "kernel_info_request", {})
                next_request = now + 0.5
            for name, message in self._receive(0.1):
                if name == "shell" and message["msg_type"] == "kernel_info_reply":
                    replied = True
                elif name == "iopub":
                    heard = True

    def _check_alive(self) -> None:
        assert self.launched is not None
        code = self.launched.process.poll()
        if code is not None:
            self.kill()
            raise KernelLost(death_reason(code, self.limits))

    def _receive(self, timeout: float) -> list[tuple[str, dict[str, Any]]]:
        """Messages waiting on shell and iopub (at most ``timeout`` s of waiting).

        Every message counts against the notebook's caps (:meth:`OutputBudget.receive`); past
        them the kernel is stopped and :class:`GiveUp` raised.
        """
        events = dict(self.poller.poll(max(0, int(timeout * 1000))))
        if any(monitor in events for monitor in self.monitors):
            # A dying kernel drops its connections too: tell the two apart.
            assert self.launched is not None
            try:
                code = self.launched.process.wait(timeout=0.5)
            except subprocess.TimeoutExpired:
                code = None
            self.kill()
            if code is not None:
                raise KernelLost(death_reason(code, self.limits))
            raise KernelLost(
                f"sent a message larger than {MAX_MESSAGE >> 20} MB (too much output at once)"
            )
        messages = []
        for name in ("iopub", "shell"):
            socket = self.sockets[name]
            if socket not in events:
                continue
            for _ in range(1000):  # drain what is there, in bounded steps
                try:
                    frames = socket.recv_multipart(zmq.NOBLOCK)
                except zmq.Again:
                    break
                try:
                    self.budget.receive(sum(len(frame) for frame in frames))
                except GiveUp:
                    self.kill()
                    raise
                try:
                    _, parts = self.session.feed_identities(frames)
                    message = self.session.deserialize(parts)
                except Exception:  # a malformed or unsigned message: ignore it
                    continue
                if isinstance(message, dict) and isinstance(message.get("content"), dict):
                    messages.append((name, message))
        return messages

    def execute(
        self,
        code: str,
        timeout: float,
        on_result: Callable[[Any], bool] | None = None,
        on_timeout: Callable[[], bool] | None = None,
        time_left: Callable[[], float] | None = None,
    ) -> Reply:
        """Run ``code``; at most ``timeout`` charged seconds without progress, then interrupt,
        then kill.

        ``on_result`` receives each payload the harness publishes (``harness.MIME``) and
        returns True when it was progress (a new case answered), which restarts the clock.
        ``on_timeout`` is told when the grader interrupts, and returns True to give up on the
        request (the kernel is then killed). ``time_left`` is what remains of the notebook's
        time: at 0 the kernel is stopped whatever the progress (:class:`GiveUp`). Raises
        :class:`KernelLost`.
        """
        if self.launched is None:
            raise KernelLost("the kernel is not running")
        content = {
            "code": code, "silent": False, "store_history": False, "user_expressions": {},
            "allow_stdin": False, "stop_on_error": False,
        }  # fmt: skip
        msg_id = self.session.send(self.sockets["shell"], "execute_request", content)["header"][
            "msg_id"
        ]
        watch = Stopwatch(self.launched.main)
        limit = timeout
        interrupted = False
        timed_out = False
        reply: dict[str, Any] | None = None
        idle = False
        printed: list[str] = []
        from .harness import MIME

        replied_at = 0.0
        while reply is None or not idle:
            self._check_alive()
            now = time.monotonic()
            if reply is not None and now - replied_at > 0.5:
                break  # the idle status was lost (zmq drops oversized messages): go on
            if time_left is not None and time_left() <= 0:
                self.kill()
                raise GiveUp(f"the notebook ran out of time ({self.limits.notebook_timeout:g} s)")
            if watch.over(limit):
                if interrupted:
                    self.kill()
                    raise KernelLost(f"did not stop within {GRACE:g} s of an interrupt")
                interrupted = timed_out = True
                if on_timeout and on_timeout():
                    self.kill()
                    raise KernelLost(f"stopped after repeated calls longer than {timeout:g} s")
                self.interrupt()
                watch.restart()
                limit = GRACE
            for name, message in self._receive(0.1 if interrupted else 0.2):
                parent = message.get("parent_header") or {}
                ours = isinstance(parent, dict) and parent.get("msg_id") == msg_id
                kind = message.get("msg_type")
                body = message["content"]
                if name == "shell":
                    if ours and kind == "execute_reply":
                        reply, replied_at = body, time.monotonic()
                    continue
                if kind == "status":
                    idle = idle or (ours and body.get("execution_state") == "idle")
                    continue
                data = body.get("data") if isinstance(body.get("data"), dict) else {}
                if ours and on_result is not None and MIME in data:
                    if on_result(data[MIME]):
                        interrupted = False
                        watch.restart()
                        limit = timeout
                    continue
                self._spend(kind, body)
                if ours and kind == "stream" and len(printed) < 65536:
                    printed.append(str(body.get("text", ""))[:65536])
        status = reply.get("status") if isinstance(reply.get("status"), str) else "error"
        return Reply(
            status,
            str(reply.get("ename", ""))[:200],
            str(reply.get("evalue", ""))[:500],
            timed_out,
            "".join(printed)[:65536],
        )

    def _spend(self, kind: str | None, body: dict[str, Any]) -> None:
        try:
            if kind == "stream":
                size = len(str(body.get("text", "")))
            elif kind in ("display_data", "execute_result", "update_display_data", "error"):
                size = len(json.dumps(body, default=str))
            else:
                size = 100
        except Exception:
            size = MAX_MESSAGE
        try:
            self.budget.spend(size)
        except KernelLost:
            self.kill()
            raise

    def interrupt(self) -> None:
        """Ask the kernel to stop what it runs (SIGINT, relayed by the jail's init)."""
        if self.launched is None:
            return
        number = signal.SIGUSR1 if self.sandbox.mode == "jail" else signal.SIGINT
        try:
            os.kill(self.launched.pid, number)
        except OSError:
            pass

    def kill(self) -> None:
        """Stop the kernel and everything it started; release its sockets and files."""
        if self.launched is not None and self.life is not None:
            self.final_starved = self.life.starved()
        launched, self.launched = self.launched, None
        for socket in self.sockets.values():
            socket.close(linger=0)
        for monitor in getattr(self, "monitors", []):
            monitor.close(linger=0)
        self.sockets, self.monitors = {}, []
        if launched is None:
            return
        try:
            if self.sandbox.mode == "jail":
                os.kill(launched.pid, signal.SIGKILL)  # init: its death ends the namespace
            else:
                os.killpg(launched.pid, signal.SIGKILL)
        except OSError:
            pass
        if self.sandbox.mode == "uid" and launched.uid is not None:
            kill_uid(launched.uid)  # also what left the kernel's session
        _stop(launched.process)
        if launched.scratch is not None:
            shutil.rmtree(launched.scratch, ignore_errors=True)
        try:
            launched.log.unlink()
        except OSError:
            pass

    def close(self) -> None:
        self.kill()
        self.context.term()


def describe_limits(limits: Limits) -> dict[str, Any]:
    """The limits as plain data, for ``grading.json``."""
    return asdict(limits)
