"""The launcher that puts a student's kernel in a sandbox, then becomes (or starts) the kernel.

The grader runs this file with its own interpreter (``python -I -S sandbox.py CONFIG``); it uses
only the standard library, so that it starts fast and imports nothing a student could have
touched. ``CONFIG`` is a JSON file only the grader can read; the launcher reads it and deletes it.

Two modes, chosen by the grader (:mod:`motionlib.grading.kernel`):

``jail`` (the grader is root, or a normal user where user namespaces are allowed)
    For a normal user, first a new user namespace in which the grader's uid is mapped to the
    kernel's uid (``config["uid"]``, 1000) and nothing else exists; its capabilities there let
    the launcher build the same jail as root's, and none of them survive the kernel's
    ``execve`` (a uid other than 0, an empty bounding set). Then new mount, PID, network, IPC
    and UTS namespaces. A fresh tmpfs becomes the root of the
    kernel's world, holding read-only bind mounts of only what Python needs (``/usr``, the
    interpreter's prefix, the virtualenv, a copy of ``motionlib`` holding only the subpackages
    the exercise set allows (``config["overlays"]``), a few files of ``/etc`` and
    ``/dev``), a fresh ``/proc``, and small private tmpfs folders: ``/home/student`` (the empty work
    folder), ``/tmp``, ``/dev/shm`` and ``/ipc`` (the kernel's sockets). The solutions, the
    grader's files and other submissions do not exist in that world. The first process of the
    namespace (``init``, root, inside the chroot) forks the kernel, which drops to an unused uid
    (no capabilities, ``no_new_privs``), sets its limits and execs ``ipykernel``. ``init`` reaps
    orphans, forwards SIGUSR1 as SIGINT (the grader's interrupt) and exits with the kernel, which
    kills every other process of the namespace. The network namespace has no interface up.
``uid`` (root, but namespaces are not allowed, as in some containers)
    The kernel drops to an unused uid (``no_new_privs``) with its limits, in a work folder only
    that uid can enter, with a scrubbed environment and a new session. It can still read what
    is readable by everyone and use the network: see ``docs/grading.md``.
``plain`` (only when the instructor asks for it)
    rlimits, a temporary work folder, a scrubbed environment and a new session; see
    ``docs/grading.md`` for what this leaves open.

In jail mode the launcher prints ``ready <pid>`` (the host pid of ``init``) or ``error <why>`` on
stdout; the grader reaches the kernel's sockets through ``/proc/<pid>/root/ipc``.
"""

from __future__ import annotations

import ctypes
import json
import os
import resource
import signal
import sys

CLONE_NEWNS = 0x00020000
CLONE_NEWUTS = 0x04000000
CLONE_NEWIPC = 0x08000000
CLONE_NEWPID = 0x20000000
CLONE_NEWNET = 0x40000000
CLONE_NEWUSER = 0x10000000
MS_RDONLY = 1
MS_NOSUID = 2
MS_NODEV = 4
MS_NOEXEC = 8
MS_REMOUNT = 32
MS_BIND = 4096
MS_REC = 16384
MS_PRIVATE = 1 << 18
MS_NOATIME = 1024
MS_NODIRATIME = 2048
MS_RELATIME = 1 << 21
MS_STRICTATIME = 1 << 24
PR_SET_PDEATHSIG = 1
PR_CAPBSET_DROP = 24
PR_SET_NO_NEW_PRIVS = 38
#: Flags of a mount that a user namespace may not clear on a bind of it: statvfs bit, mount bit.
LOCKED = (
    (os.ST_NOSUID, MS_NOSUID),
    (os.ST_NODEV, MS_NODEV),
    (os.ST_NOEXEC, MS_NOEXEC),
    (os.ST_NOATIME, MS_NOATIME),
    (os.ST_NODIRATIME, MS_NODIRATIME),
    (os.ST_RELATIME, MS_RELATIME),
)

_libc = ctypes.CDLL(None, use_errno=True)


def _check(result: int, what: str) -> None:
    if result != 0:
        errno = ctypes.get_errno()
        raise OSError(errno, f"{what}: {os.strerror(errno)}")


def _mount(source: str | None, target: str, fstype: str | None, flags: int, data: str = "") -> None:
    _check(
        _libc.mount(
            source.encode() if source else None,
            target.encode(),
            fstype.encode() if fstype else None,
            ctypes.c_ulong(flags),
            data.encode() if data else None,
        ),
        f"mount {target}",
    )


def _prctl(option: int, value: int) -> None:
    _check(_libc.prctl(option, ctypes.c_ulong(value), 0, 0, 0), "prctl")


def set_limits(limits: dict[str, int]) -> None:
    """Apply the resource limits of the kernel process (inherited by its children)."""
    pairs = {
        resource.RLIMIT_CPU: (limits["cpu"], limits["cpu"] + 5),
        resource.RLIMIT_AS: (limits["memory"], limits["memory"]),
        resource.RLIMIT_FSIZE: (limits["fsize"], limits["fsize"]),
        resource.RLIMIT_NOFILE: (256, 256),
        resource.RLIMIT_CORE: (0, 0),
    }
    if limits.get("nproc"):
        pairs[resource.RLIMIT_NPROC] = (limits["nproc"], limits["nproc"])
    for which, (soft, hard) in pairs.items():
        _, current_hard = resource.getrlimit(which)
        if current_hard != resource.RLIM_INFINITY:
            hard = min(hard, current_hard)
            soft = min(soft, hard)
        resource.setrlimit(which, (soft, hard))


def _quiet_stdio() -> None:
    # stdin and stdout go nowhere: the grader reads only the kernel's sockets, and a kernel that
    # writes to a pipe nobody reads would block. stderr stays (a size-capped log file).
    null = os.open("/dev/null", os.O_RDWR)
    os.dup2(null, 0)
    os.dup2(null, 1)
    if null > 2:
        os.close(null)


def _close_fds(keep: tuple[int, ...] = ()) -> None:
    for fd in range(3, 1024):
        if fd not in keep:
            try:
                os.close(fd)
            except OSError:
                pass


# ------------------------------------------------------------------ jail


def _ensure(path: str, directory: bool) -> None:
    if directory:
        os.makedirs(path, mode=0o755, exist_ok=True)
    else:
        os.makedirs(os.path.dirname(path), mode=0o755, exist_ok=True)
        if not os.path.exists(path):
            with open(path, "w"):
                pass


def _bind(root: str, path: str, device: bool = False, source: str | None = None) -> None:
    """Bind ``source`` (default ``path``) read-only at ``path`` under ``root`` (a device node
    stays usable). The flags of the host's mount are kept: a user namespace may not clear them."""
    source = source or path
    if not os.path.exists(source):
        return
    target = root + path
    _ensure(target, os.path.isdir(source))
    _mount(source, target, None, MS_BIND | MS_REC)
    flags = MS_BIND | MS_REMOUNT | MS_NOSUID | (MS_NOEXEC if device else MS_NODEV | MS_RDONLY)
    host = os.statvfs(source).f_flag
    for bit, flag in LOCKED:
        if host & bit:
            flags |= flag
    if not flags & (MS_NOATIME | MS_RELATIME):
        flags |= MS_STRICTATIME  # else the remount would ask for relatime, a change
    _mount(None, target, None, flags)


def _tmpfs(target: str, size: int, mode: int, uid: int | None = 0, gid: int | None = 0) -> None:
    """A tmpfs at ``target``; owned by ``uid`` (None: by the caller, as in a user namespace,
    where uid 0 does not exist)."""
    os.makedirs(target, mode=0o755, exist_ok=True)
    options = f"size={size},mode={mode:o}"
    if uid is not None:
        options += f",uid={uid},gid={gid}"
    _mount("tmpfs", target, "tmpfs", MS_NOSUID | MS_NODEV, options)


def build_root(config: dict) -> None:
    """Make the kernel's filesystem under ``config["root"]`` (run inside the new namespaces)."""
    root, uid, gid = config["root"], config["uid"], config["gid"]
    disk = config["limits"]["disk"]
    owner = None if config.get("userns") else 0  # the jail's root: no uid 0 in a user namespace
    _tmpfs(root, 8 << 20, 0o755, owner, owner)
    for top in ("bin", "lib", "lib32", "lib64", "libx32", "sbin"):
        host = "/" + top
        if os.path.islink(host):
            os.symlink(os.readlink(host), root + host)
        elif os.path.isdir(host):
            _bind(root, host)
    # The private folders first, the binds after: a virtualenv or package that lives under /tmp
    # (a CI checkout in /tmp, say) must stay visible through the kernel's own /tmp.
    _tmpfs(root + "/tmp", disk, 0o1777, owner, owner)
    _tmpfs(root + config["home"], disk, 0o700, uid, gid)
    _tmpfs(root + config["ipc"], 1 << 20, 0o700, uid, gid)
    for path in config["binds"]:
        _bind(root, path)
    for source, path in config.get("overlays", []):  # after the binds: over what they hold
        _bind(root, path, source=source)
    for name in ("null", "zero", "random", "urandom"):
        _bind(root, "/dev/" + name, device=True)
    for name, target in (("fd", "/proc/self/fd"), ("stdin", "/proc/self/fd/0")):
        os.symlink(target, f"{root}/dev/{name}")
    os.symlink("/proc/self/fd/1", f"{root}/dev/stdout")
    os.symlink("/proc/self/fd/2", f"{root}/dev/stderr")
    _tmpfs(root + "/dev/shm", 16 << 20, 0o1777, owner, owner)
    os.makedirs(root + "/proc", mode=0o555)
    _mount("proc", root + "/proc", "proc", MS_NOSUID | MS_NODEV | MS_NOEXEC)
    os.makedirs(root + "/etc", mode=0o755, exist_ok=True)
    with open(root + "/etc/passwd", "w") as file:
        file.write(
            "root:x:0:0:root:/root:/usr/sbin/nologin\n"
            f"student:x:{uid}:{gid}:student:{config['home']}:/usr/sbin/nologin\n"
        )
    with open(root + "/etc/group", "w") as file:
        file.write(f"root:x:0:\nstudent:x:{gid}:\n")
    with open(root + "/etc/hosts", "w") as file:
        file.write("127.0.0.1 localhost\n")
    for name, text in config.get("files", {}).items():
        path = root + config["home"] + "/" + name
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w") as file:
            file.write(text)
        os.chown(path, uid, gid)
    for dirpath, _, _ in os.walk(root + config["home"]):
        os.chown(dirpath, uid, gid)
    connection = root + config["ipc"] + "/kernel.json"
    with open(os.open(connection, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600), "w") as file:
        json.dump(config["connection"], file)
    os.chown(connection, uid, gid)
    _mount(None, root, None, MS_REMOUNT | MS_RDONLY | MS_NOSUID | MS_NODEV)


def _exec_kernel(config: dict) -> None:
    """In the kernel's process: drop privileges, set limits, exec the kernel. Never returns."""
    try:
        os.setsid()
        if not config.get("userns"):  # a user namespace has denied setgroups: none to drop
            os.setgroups([])
        _drop_bounding_set()
        os.setresgid(config["gid"], config["gid"], config["gid"])
        os.setresuid(config["uid"], config["uid"], config["uid"])
        _prctl(PR_SET_NO_NEW_PRIVS, 1)
        _prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
        set_limits(config["limits"])
        os.umask(0o077)
        os.chdir(config["home"])
        _quiet_stdio()
        for number in (signal.SIGUSR1, signal.SIGTERM, signal.SIGINT):
            signal.signal(number, signal.SIG_DFL)
        os.execve(config["argv"][0], config["argv"], config["env"])
    except BaseException as exc:
        os.write(2, f"sandbox: cannot start the kernel: {exc}\n".encode())
    os._exit(127)


def _drop_bounding_set() -> None:
    """No capability can ever come back to this process or its children (even by exec)."""
    for capability in range(64):
        if _libc.prctl(PR_CAPBSET_DROP, ctypes.c_ulong(capability), 0, 0, 0) != 0:
            if ctypes.get_errno() == 22:  # EINVAL: past the last capability of this kernel
                break
            raise OSError(ctypes.get_errno(), "cannot drop the capabilities")


def _write(path: str, text: str) -> None:
    with open(path, "w") as file:
        file.write(text)


def enter_user_namespace(uid: int, gid: int) -> None:
    """A new user namespace where the caller's uid and gid are ``uid`` and ``gid``, alone."""
    outer_uid, outer_gid = os.getuid(), os.getgid()
    _check(_libc.unshare(CLONE_NEWUSER), "unshare (user namespace)")
    _write("/proc/self/setgroups", "deny")
    _write("/proc/self/uid_map", f"{uid} {outer_uid} 1\n")
    _write("/proc/self/gid_map", f"{gid} {outer_gid} 1\n")


def _init(config: dict, report: int) -> None:
    """PID 1 of the new namespace: build the root, start the kernel, reap, exit with it."""
    try:
        # Dies with the outer launcher (the grader kills that one, or init itself, to stop all).
        _prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
        build_root(config)
        os.chroot(config["root"])
        os.chdir("/")
    except BaseException as exc:
        os.write(report, f"error {exc}\n".encode())
        os._exit(1)
    kernel = os.fork()
    if kernel == 0:
        os.close(report)
        _close_fds()
        _exec_kernel(config)
    signal.signal(signal.SIGUSR1, lambda *_: _kill(kernel, signal.SIGINT))
    signal.signal(signal.SIGTERM, lambda *_: _kill(kernel, signal.SIGKILL))
    os.write(report, b"ok\n")
    os.close(report)
    _close_fds()
    while True:
        try:
            pid, status = os.wait()
        except ChildProcessError:
            os._exit(1)
        if pid == kernel:
            os._exit(_code(status))


def _kill(pid: int, number: int) -> None:
    try:
        os.kill(pid, number)
    except ProcessLookupError:
        pass


def _code(status: int) -> int:
    if os.WIFSIGNALED(status):
        return 128 + os.WTERMSIG(status)
    return os.WEXITSTATUS(status)


def run_jail(config: dict) -> int:
    """The outer launcher: new namespaces, fork ``init``, report, wait for it."""
    flags = CLONE_NEWNS | CLONE_NEWPID | CLONE_NEWNET | CLONE_NEWIPC | CLONE_NEWUTS
    try:
        if config.get("userns"):
            enter_user_namespace(config["uid"], config["gid"])
        _check(_libc.unshare(flags), "unshare")
        _mount(None, "/", None, MS_REC | MS_PRIVATE)
    except OSError as exc:
        print(f"error {exc}", flush=True)
        return 1
    read_end, write_end = os.pipe()
    child = os.fork()
    if child == 0:
        os.close(read_end)
        _init(config, write_end)
    os.close(write_end)
    signal.signal(signal.SIGTERM, lambda *_: _kill(child, signal.SIGKILL))
    with os.fdopen(read_end) as pipe:
        answer = pipe.readline().strip()
    if answer == "ok":
        print(f"ready {child}", flush=True)
    else:
        print(answer or "error the sandbox's init died", flush=True)
    _, status = os.waitpid(child, 0)
    return _code(status)


# ------------------------------------------------------------------ plain


def run_plain(config: dict) -> None:
    """Limits, a new session and the work folder, and in ``uid`` mode a separate uid; exec."""
    os.setsid()
    if config["mode"] == "uid":
        os.setgroups([])
        os.setresgid(config["gid"], config["gid"], config["gid"])
        os.setresuid(config["uid"], config["uid"], config["uid"])
        _prctl(PR_SET_NO_NEW_PRIVS, 1)
        _prctl(PR_SET_PDEATHSIG, signal.SIGKILL)  # a change of uid clears it
    set_limits(config["limits"])
    os.umask(0o077)
    os.chdir(config["home"])
    print("ready", os.getpid(), flush=True)
    _quiet_stdio()
    os.execve(config["argv"][0], config["argv"], config["env"])


def main(argv: list[str]) -> int:
    # Die with the grader's thread that started us, so that nothing outlives a killed grader.
    _prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
    path = argv[1]
    with open(path) as file:
        config = json.load(file)
    os.unlink(path)
    if config["mode"] == "jail":
        return run_jail(config)
    run_plain(config)
    return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
