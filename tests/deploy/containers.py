"""Shared pieces of the container tests (tests/deploy): podman with the project's containers.conf, the
image, containers on the host network at free loopback ports, health, logs, clean-up, and the
Python gRPC client generated from proto/ at test time.

A test for another container (e.g. a controller simulator image) uses the same pieces: `Container`
takes any image, command and environment; `free_port` and `wait_serving` apply to any gRPC server."""

import importlib
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import uuid

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MODELS_DIR = "/var/lib/synergos/models"
TEST_LABEL = "synergos.test=1"
SKIP = 77  # ctest SKIP_RETURN_CODE


def containers_conf():
    return os.environ.get("CONTAINERS_CONF") or os.path.join(ROOT, "deploy", "podman", "containers.conf")


def image():
    return os.environ.get("SYNERGOS_TEST_IMAGE", "localhost/synergos:latest")


def podman_cmd():
    return ["podman"]


def podman(*args, check=True, timeout=180, quiet=False):
    env = dict(os.environ, CONTAINERS_CONF=containers_conf())
    p = subprocess.run(podman_cmd() + list(args), env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       text=True, timeout=timeout)
    if check and p.returncode != 0:
        raise RuntimeError("podman %s failed (%d): %s" % (" ".join(args), p.returncode, p.stderr.strip()))
    return p


def probe():
    """(usable, reason): podman is installed and answers `podman info` with the project's settings."""
    if shutil.which("podman") is None:
        return False, "podman is not installed (bash deploy/install-deps.sh deploy)"
    try:
        p = podman("info", "--format", "{{.Host.OCIRuntime.Name}}", check=False, timeout=60)
    except subprocess.TimeoutExpired:
        return False, "`podman info` did not answer within 60 s"
    if p.returncode != 0:
        return False, "`podman info` failed: " + (p.stderr.strip().splitlines() or ["?"])[-1]
    return True, "podman with runtime " + p.stdout.strip()


def require_podman():
    """Exits with the skip code (and says why) when podman cannot run containers on this machine.
    SYNERGOS_REQUIRE_CONTAINERS=1 turns that into a failure."""
    ok, reason = probe()
    if ok:
        return
    if os.environ.get("SYNERGOS_REQUIRE_CONTAINERS") == "1":
        sys.exit("container tests cannot run: " + reason)
    print("SKIP: container tests need a usable podman: " + reason)
    sys.exit(SKIP)


def require_image():
    if podman("image", "exists", image(), check=False).returncode != 0:
        sys.exit("image %s is missing: run deploy/build-image.sh (the test container_image does)" % image())


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def remove_test_containers():
    p = podman("ps", "-a", "-q", "--filter", "label=" + TEST_LABEL, check=False)
    ids = p.stdout.split()
    if ids:
        podman("rm", "-f", "-t", "0", *ids, check=False)


class Container:
    """One detached container on the host network (`--network=host`), removed by `remove()`."""

    def __init__(self, args=(), env=None, mounts=(), image_name=None, tag="synergos", entrypoint=None):
        self.name = "%s-test-%s" % (tag, uuid.uuid4().hex[:8])
        cmd = ["run", "-d", "--network=host", "--name", self.name, "--label", TEST_LABEL]
        for k, v in sorted((env or {}).items()):
            cmd += ["-e", "%s=%s" % (k, v)]
        for m in mounts:
            cmd += ["-v", m]
        if entrypoint is not None:
            cmd += ["--entrypoint", entrypoint]
        cmd += [image_name or image()] + list(args)
        podman(*cmd)

    def running(self):
        p = podman("inspect", "--format", "{{.State.Running}}", self.name, check=False)
        return p.returncode == 0 and p.stdout.strip() == "true"

    def logs(self):
        p = podman("logs", self.name, check=False)
        return p.stdout + p.stderr

    def kill(self, signal="KILL"):
        podman("kill", "--signal", signal, self.name, check=False)

    def stop(self, timeout=10):
        podman("stop", "-t", str(timeout), self.name, timeout=timeout + 60)

    def start(self):
        podman("start", self.name)

    def exit_code(self):
        return int(podman("inspect", "--format", "{{.State.ExitCode}}", self.name).stdout.strip())

    def healthcheck(self):
        """Runs the image's HEALTHCHECK once: True when healthy."""
        return podman("healthcheck", "run", self.name, check=False).returncode == 0

    def remove(self):
        podman("rm", "-f", "-t", "2", self.name, check=False)


def generate_client(work):
    """The Python modules of proto/ and of the standard health protocol, in `work`; imported."""
    out = os.path.join(work, "generated")
    os.makedirs(out, exist_ok=True)
    protos = ["synergos/v1/%s.proto" % n for n in
              ("common", "model", "robot", "scene", "planning", "mapping", "synergies", "evaluation",
               "execution")]
    try:
        import grpc_tools  # noqa: F401
        cmd = [sys.executable, "-m", "grpc_tools.protoc"]
    except ImportError:
        plugin = shutil.which("grpc_python_plugin")
        if not plugin or not shutil.which("protoc"):
            sys.exit("neither grpc_tools nor protoc + grpc_python_plugin is installed")
        cmd = ["protoc", "--plugin=protoc-gen-grpc_python=" + plugin]
    base = cmd + ["--python_out=" + out, "--grpc_python_out=" + out]
    subprocess.check_call(base + ["-I", os.path.join(ROOT, "proto")] + protos)
    subprocess.check_call(base + ["-I", os.path.join(ROOT, "tests", "server", "grpc"), "health/v1/health.proto"])
    for pkg in ("synergos", "synergos/v1", "health", "health/v1"):
        open(os.path.join(out, pkg, "__init__.py"), "a").close()
    sys.path.insert(0, out)
    mods = {}
    for n in ("common", "robot", "scene", "planning", "mapping", "synergies", "evaluation", "execution"):
        mods[n] = importlib.import_module("synergos.v1.%s_pb2" % n)
        mods[n + "_grpc"] = importlib.import_module("synergos.v1.%s_pb2_grpc" % n)
    mods["health"] = importlib.import_module("health.v1.health_pb2")
    mods["health_grpc"] = importlib.import_module("health.v1.health_pb2_grpc")
    return mods


def wait_serving(mods, address, timeout=90, container=None):
    """Waits until grpc.health.v1 Check at `address` says SERVING; raises with the logs otherwise."""
    import grpc
    deadline = time.time() + timeout
    last = None
    while time.time() < deadline:
        if container is not None and not container.running():
            raise RuntimeError("container %s exited: %s" % (container.name, container.logs()[-3000:]))
        try:
            with grpc.insecure_channel(address) as ch:
                r = mods["health_grpc"].HealthStub(ch).Check(mods["health"].HealthCheckRequest(), timeout=2)
                if r.status == mods["health"].HealthCheckResponse.SERVING:
                    return
        except grpc.RpcError as e:
            last = e.code()
        time.sleep(0.1)
    logs = container.logs()[-3000:] if container is not None else ""
    raise RuntimeError("%s not SERVING within %d s (last: %s) %s" % (address, timeout, last, logs))


class TempDir:
    def __init__(self, tag):
        self.path = tempfile.mkdtemp(prefix=tag + "-")

    def __enter__(self):
        return self.path

    def __exit__(self, *exc):
        shutil.rmtree(self.path, ignore_errors=True)
