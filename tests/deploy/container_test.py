#!/usr/bin/python3
"""Containerised service tests (ctest label `container`, docs/deploy.md "Tests"). One case per run:

  image         build (or reuse) the image with deploy/build-image.sh from the build's binaries
  server-suite  tests/server's C++ integration suite against synergosd in the image
  python-client tests/server's Python client against synergosd in the image
  restart       configuration from a mounted file and the environment, the HEALTHCHECK, a model
                learned, the container stopped and started: its models come back
  replicas      two synergosd containers sharing a model store behind nginx (grpc_pass): calls spread,
                a robot pinned by x-robot-id, a model written through one replica used by the other,
                TLS at the proxy, a replica killed mid-load
  kube-play     deploy/kubernetes/synergosd.yaml run by `podman kube play` on the host network
  execution     synergosd and synergos-controller-sim in separate containers: the simulator
                registers, `synergos execute` (in a third container) runs to SUCCEEDED, and the
                simulator's container killed mid-execution aborts it with the documented reason

Every container runs with --network=host on free loopback ports. A case exits 77 (skipped) when
podman cannot run containers here (containers.require_podman says why)."""

import argparse
import json
import os
import random
import re
import shutil
import subprocess
import sys
import threading
import time

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import containers  # noqa: E402
from containers import ROOT  # noqa: E402

LAUNCHER = os.path.join(os.path.dirname(os.path.abspath(__file__)), "synergosd_in_container.py")


# ------------------------------------------------------------------ client side

class Api:
    """Stubs over one channel; `metadata` is sent with every call (e.g. x-robot-id)."""

    def __init__(self, m, address, metadata=(), credentials=None, options=()):
        import grpc
        self.m = m
        self.grpc = grpc
        if credentials is None:
            self.channel = grpc.insecure_channel(address, options=list(options))
        else:
            self.channel = grpc.secure_channel(address, credentials, options=list(options))
        self.metadata = list(metadata)
        self.robot = m["robot_grpc"].RobotStub(self.channel)
        self.scene = m["scene_grpc"].SceneStub(self.channel)
        self.planning = m["planning_grpc"].PlanningStub(self.channel)
        self.synergies = m["synergies_grpc"].SynergiesStub(self.channel)
        self.evaluation = m["evaluation_grpc"].EvaluationStub(self.channel)
        self.mapping = m["mapping_grpc"].MappingStub(self.channel)

    def call(self, method, request, timeout=60):
        return method(request, timeout=timeout, metadata=self.metadata)

    def close(self):
        self.channel.close()


# Which calls a client may send again after UNAVAILABLE: those whose repetition changes nothing on
# the server (docs/deploy.md, "Failures and retries"). Scene edits, model writes and Learn are not in
# it: after a failure the client reads the state back and decides.
IDEMPOTENT = {"Plan", "PlanWithProgress", "GetScene", "GetSceneVersion", "EvaluatePath", "ListModels",
              "GetModel", "TaskLikeness", "SelectForTask", "GetRobot", "GetGroup", "GetNamedState",
              "ComputeFk", "ComputeIk", "MapFile"}


def call_with_retry(api, method_name, method, request, attempts=4, timeout=60):
    """(response, [codes of the failed attempts]). Retries only idempotent calls, on UNAVAILABLE."""
    failures = []
    for attempt in range(attempts):
        try:
            return api.call(method, request, timeout=timeout), failures
        except api.grpc.RpcError as e:
            failures.append(e.code())
            if method_name not in IDEMPOTENT or e.code() != api.grpc.StatusCode.UNAVAILABLE:
                raise
            time.sleep(0.2 * (attempt + 1))
    raise RuntimeError("%s still UNAVAILABLE after %d attempts" % (method_name, attempts))


def demo_plan(m, request_id, planner="rrtconnect", model="none", allowed=10.0, instances=1):
    p = m["planning"]
    return p.PlanRequest(header=m["common"].RequestHeader(request_id=request_id), group="arms",
                         goal=p.PlanGoal(named_state="ready"), planner=planner, model=model,
                         allowed_time_s=allowed, num_instances=instances)


def left_arm_home(api):
    m = api.m
    group = api.call(api.robot.GetGroup, m["robot"].GetGroupRequest(group="left_arm")).group
    desc = api.call(api.robot.GetRobot, m["robot"].GetRobotRequest())
    home = [s for s in desc.named_states if s.name == "home"][0]
    values = dict(zip(home.values.names, home.values.positions))
    return list(group.joint_names), [values[j] for j in group.joint_names]


def learn_request(api, name, task):
    """A left-arm model learned from a synthetic timed recording around `home`."""
    import math
    m = api.m
    names, home = left_arm_home(api)
    rnd = random.Random(5)
    points = []
    for k in range(300):
        phase = 0.02 * k
        points.append(m["common"].TrajectoryPoint(
            positions=[home[j] + 0.3 * math.sin(phase + j) + 0.01 * rnd.gauss(0, 1) for j in range(6)],
            time_from_start_s=0.01 * k))
    rec = m["synergies"].MappedRecording(name="synthetic-" + task,
                                         configurations=m["common"].JointTrajectory(joint_names=names, points=points))
    return m["synergies"].LearnRequest(name=name, task=task, group="left_arm", learn_first_order=True,
                                       recordings=[rec], replace=True)


def home_arm_path(api, delta):
    m = api.m
    names, home = left_arm_home(api)
    pts = [m["common"].TrajectoryPoint(positions=[home[j] + (delta * k / 2.0 if j == 0 else 0.0) for j in range(6)])
           for k in range(3)]
    return m["common"].JointTrajectory(joint_names=names, points=pts)


def box_object(m, name, x):
    s = m["scene"]
    return s.CollisionObject(
        name=name, pose=m["common"].Pose(position=m["common"].Vector3(x=x, y=2.0, z=0.5),
                                         orientation=m["common"].Quaternion(w=1.0)),
        shapes=[s.ObjectShape(geometry=s.Geometry(box=s.Geometry.Box(size=m["common"].Vector3(x=0.1, y=0.1, z=0.1))))])


def request_ids(log, method):
    """Request ids of the calls of `method` that a server's debug log reports answered."""
    return set(re.findall(r"\[([^\]\s]+)\] %s \w+ in" % re.escape(method), log))


def check(cond, what):
    if not cond:
        raise AssertionError(what)
    print("ok: " + what)


# ------------------------------------------------------------------ cases

def case_image(args):
    containers.require_podman()
    containers.remove_test_containers()  # left by an interrupted earlier run
    start = time.time()
    subprocess.check_call(["bash", os.path.join(ROOT, "deploy", "build-image.sh"), "--build-dir", args.build_dir,
                           "--tag", containers.image()])
    print("image ready in %.1f s" % (time.time() - start))
    inspect = json.loads(containers.podman("image", "inspect", containers.image()).stdout)[0]
    cfg = inspect["Config"]
    check(cfg.get("User", "").split(":")[0] == "10001", "the image runs as uid 10001, not root")
    health = (inspect.get("Healthcheck") or inspect.get("HealthCheck") or cfg.get("Healthcheck") or {}).get("Test", [])
    check(any("synergos-healthcheck" in t for t in health), "the image's HEALTHCHECK runs the grpc health check")
    p = containers.podman("run", "--rm", "--network=none", "--label", containers.TEST_LABEL, containers.image(),
                          "synergos-controller-sim", "--help", check=False)
    check(p.returncode == 0 and "--drop-heartbeats-after" in p.stdout,
          "synergos-controller-sim runs in the image (its runtime libraries are there)")


def case_server_suite(args):
    containers.require_podman()
    containers.require_image()
    env = dict(os.environ, SYNERGOS_TEST_SYNERGOSD=LAUNCHER, CONTAINERS_CONF=containers.containers_conf())
    try:
        rc = subprocess.call([args.server_test], env=env)
    finally:
        containers.remove_test_containers()
    sys.exit(rc)


def case_python_client(args):
    containers.require_podman()
    containers.require_image()
    env = dict(os.environ, CONTAINERS_CONF=containers.containers_conf())
    try:
        rc = subprocess.call(["/usr/bin/python3", os.path.join(ROOT, "tests", "server", "python_client_test.py"),
                              "--synergosd", LAUNCHER, "--proto-dir", os.path.join(ROOT, "proto")], env=env)
    finally:
        containers.remove_test_containers()
    sys.exit(rc)


def case_restart(args):
    containers.require_podman()
    containers.require_image()
    with containers.TempDir("synergos-restart") as work:
        m = containers.generate_client(work)
        models = os.path.join(work, "models")
        os.makedirs(models)
        config = os.path.join(work, "synergosd.json")
        # The file sets the scene and the log level; the environment overrides the level (debug lines
        # in the log prove it) and sets the address.
        with open(config, "w") as f:
            json.dump({"robots_dir": "/usr/share/synergos/robots", "models_dir": containers.MODELS_DIR,
                       "scene": "table", "log_level": "warn"}, f)
        os.chmod(config, 0o644)
        port = containers.free_port()
        address = "127.0.0.1:%d" % port
        c = containers.Container(env={"SYNERGOS_LISTEN": address, "SYNERGOS_LOG_LEVEL": "debug",
                                      "SYNERGOS_WORKERS": "2"},
                                 mounts=["%s:%s:U" % (models, containers.MODELS_DIR),
                                         "%s:/etc/synergos/synergosd.json:ro" % config])
        try:
            containers.wait_serving(m, address, container=c)
            check(c.healthcheck(), "the image's HEALTHCHECK reports the running server healthy")
            uid = containers.podman("exec", c.name, "id", "-u").stdout.strip()
            check(uid == "10001", "synergosd runs as uid 10001 in the container")
            api = Api(m, address)
            scene = api.call(api.scene.GetScene, m["scene"].GetSceneRequest())
            check(len(scene.objects) > 0, "the scene of the mounted configuration file (table) is loaded")
            plan = api.call(api.planning.Plan, demo_plan(m, "restart-plan-1"))
            check(plan.result.status.code == m["common"].Status.SUCCESS, "plan home -> ready succeeds")
            learned = api.call(api.synergies.Learn, learn_request(api, "learned_in_container", "reach"))
            sha = learned.summary.sha256
            check(os.path.exists(os.path.join(models, "learned_in_container.synm")),
                  "the learned model is written to the mounted model store")
            ev = api.call(api.evaluation.EvaluatePath, m["evaluation"].EvaluatePathRequest(
                group="left_arm", path=home_arm_path(api, 0.2), model="learned_in_container"))
            check(ev.valid and ev.model == "learned_in_container", "the learned model evaluates a path")
            logs = c.logs()
            check("restart-plan-1" in logs, "SYNERGOS_LOG_LEVEL=debug overrides the file's warn")
            api.close()

            c.stop(timeout=20)
            check(c.exit_code() == 0, "SIGTERM (podman stop) drains and exits 0")
            c.start()
            containers.wait_serving(m, address, container=c)
            api = Api(m, address)
            got = api.call(api.synergies.GetModel, m["synergies"].GetModelRequest(name="learned_in_container"))
            check(got.summary.sha256 == sha, "after the restart the learned model is back, same sha256")
            listed = [s.name for s in api.call(api.synergies.ListModels, m["synergies"].ListModelsRequest()).models]
            check("free_movement" in listed, "the shipped default models are back too")
            plan = api.call(api.planning.Plan, demo_plan(m, "restart-plan-2"))
            check(plan.result.status.code == m["common"].Status.SUCCESS, "a plan succeeds after the restart")
            ev2 = api.call(api.evaluation.EvaluatePath, m["evaluation"].EvaluatePathRequest(
                group="left_arm", path=home_arm_path(api, 0.2), model="learned_in_container"))
            check(ev2.human_likeness == ev.human_likeness and ev2.fraction_in_box == ev.fraction_in_box,
                  "the reloaded model gives the same path metrics as before the restart")
            api.close()
        except Exception:
            print(c.logs()[-4000:])
            raise
        finally:
            c.remove()


def nginx_config(work, servers, listen, tls_listen, cert, key):
    lines = open(os.path.join(ROOT, "deploy", "proxy", "nginx-grpc.conf.in")).read().splitlines()
    text = "\n".join(line for line in lines if not line.lstrip().startswith("#")) + "\n"
    text = (text.replace("@SERVERS@", "\n    ".join("server %s max_fails=1 fail_timeout=5s;" % s for s in servers))
            .replace("@LISTEN@", listen).replace("@TLS_LISTEN@", tls_listen)
            .replace("@CERT@", cert).replace("@KEY@", key))
    path = os.path.join(work, "nginx.conf")
    with open(path, "w") as f:
        f.write(text)
    os.chmod(path, 0o644)
    return path


def make_certificate(work):
    """A self-signed certificate for 127.0.0.1 (openssl), readable by the container user."""
    tls = os.path.join(work, "tls")
    os.makedirs(tls)
    subprocess.check_call(["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "2",
                           "-subj", "/CN=synergos-proxy", "-addext", "subjectAltName=IP:127.0.0.1,DNS:localhost",
                           "-keyout", os.path.join(tls, "proxy.key"), "-out", os.path.join(tls, "proxy.pem")],
                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    for f in os.listdir(tls):
        os.chmod(os.path.join(tls, f), 0o644)
    os.chmod(tls, 0o755)
    return tls


def case_replicas(args):
    containers.require_podman()
    containers.require_image()
    with containers.TempDir("synergos-replicas") as work:
        os.chmod(work, 0o755)
        m = containers.generate_client(work)
        store = os.path.join(work, "store")
        os.makedirs(store)
        ports = [containers.free_port() for _ in range(4)]
        replicas = {}
        proxy = None
        try:
            for i, name in enumerate(("a", "b")):
                replicas[name] = containers.Container(
                    tag="synergos-" + name,
                    env={"SYNERGOS_LISTEN": "127.0.0.1:%d" % ports[i], "SYNERGOS_LOG_LEVEL": "debug",
                         "SYNERGOS_WORKERS": "2"},
                    mounts=["%s:%s:U" % (store, containers.MODELS_DIR)])
            address = {n: "127.0.0.1:%d" % ports[i] for i, n in enumerate(("a", "b"))}
            for n, c in replicas.items():
                containers.wait_serving(m, address[n], container=c)
            tls_dir = make_certificate(work) if shutil.which("openssl") else None
            conf = nginx_config(work, list(address.values()), "127.0.0.1:%d" % ports[2], "127.0.0.1:%d" % ports[3],
                                "/etc/synergos/tls/proxy.pem", "/etc/synergos/tls/proxy.key")
            mounts = ["%s:/etc/synergos/nginx.conf:ro" % conf]
            if tls_dir:
                mounts.append("%s:/etc/synergos/tls:ro" % tls_dir)
            proxy = containers.Container(tag="synergos-proxy", mounts=mounts, entrypoint="/usr/sbin/nginx",
                                         args=["-c", "/etc/synergos/nginx.conf", "-e", "stderr", "-g", "daemon off;"])
            front = "127.0.0.1:%d" % ports[2]
            containers.wait_serving(m, front, container=proxy)
            print("replicas %s behind nginx at %s" % (address, front))

            # 1. Calls without x-robot-id spread over the replicas, per call on one connection.
            api = Api(m, front)
            ids = ["spread-%d" % i for i in range(16)]
            lock = threading.Lock()
            done = []

            def plan_worker(chunk):
                for rid in chunk:
                    r = api.call(api.planning.Plan, demo_plan(m, rid))
                    with lock:
                        done.append(r.result.status.code == m["common"].Status.SUCCESS)
            threads = [threading.Thread(target=plan_worker, args=(ids[k::4],)) for k in range(4)]
            for t in threads:
                t.start()
            for t in threads:
                t.join()
            check(len(done) == 16 and all(done), "16 plans through the proxy succeed")
            served = {n: request_ids(c.logs(), "Planning.Plan") & set(ids) for n, c in replicas.items()}
            print("plans per replica: %s" % {n: len(s) for n, s in served.items()})
            check(len(served["a"]) + len(served["b"]) == 16 and min(len(s) for s in served.values()) >= 3,
                  "the plans of one client channel spread over both replicas (at least 3 each)")

            # 2. Pinning: each robot's calls reach one replica, which holds its scene edits.
            owner = {}
            for k in range(4):
                robot = "robot-%d" % k
                pinned = Api(m, front, metadata=[("x-robot-id", robot)])
                pinned.call(pinned.scene.ApplySceneDiff, m["scene"].ApplySceneDiffRequest(
                    header=m["common"].RequestHeader(request_id="%s-edit" % robot),
                    changes=[m["scene"].SceneChange(add=m["scene"].SceneChange.Add(object=box_object(m, robot + "_box", 1.0 + k)))]))
                seen = []
                for j in range(6):
                    got = pinned.call(pinned.scene.GetScene, m["scene"].GetSceneRequest(
                        header=m["common"].RequestHeader(request_id="%s-get-%d" % (robot, j))))
                    seen.append(robot + "_box" in [o.name for o in got.objects])
                check(all(seen), "%s: 6 GetScene calls through the proxy all see its own edit" % robot)
                pinned.close()
                logs = {n: c.logs() for n, c in replicas.items()}
                where = [n for n in logs if "[%s-edit]" % robot in logs[n]]
                check(len(where) == 1, "%s: its edit reached one replica" % robot)
                owner[robot] = where[0]
                others = [n for n in logs if n != where[0]]
                check(all("[%s-get-" % robot not in logs[n] for n in others),
                      "%s: none of its GetScene calls reached another replica" % robot)
            print("robot owners: %s" % owner)

            # 3. Shared model store: written through a, used by b.
            api_a, api_b = Api(m, address["a"]), Api(m, address["b"])
            learned = api_a.call(api_a.synergies.Learn, learn_request(api_a, "learned_on_a", "reach"))
            got = api_b.call(api_b.synergies.GetModel, m["synergies"].GetModelRequest(name="learned_on_a"))
            check(got.summary.sha256 == learned.summary.sha256, "a model learned through replica a is found by b")
            ev = api_b.call(api_b.evaluation.EvaluatePath, m["evaluation"].EvaluatePathRequest(
                group="left_arm", path=home_arm_path(api_b, 0.2), model="learned_on_a"))
            check(ev.valid and ev.model == "learned_on_a" and ev.fraction_in_box >= 0,
                  "replica b evaluates a path with the model learned on a")
            fm = open(os.path.join(ROOT, "robots", "madar", "models", "free_movement.synm"), "rb").read()
            put = api_a.call(api_a.synergies.PutModel, m["synergies"].PutModelRequest(name="fm_shared", file=fm, replace=True))
            plan = api_b.call(api_b.planning.Plan, demo_plan(m, "shared-plan", planner="zos_rrtconnect",
                                                               model="fm_shared", instances=2))
            check(plan.result.status.code == m["common"].Status.SUCCESS and
                  plan.result.model_sha256 == put.summary.sha256,
                  "replica b plans with a model uploaded through a (same sha256)")
            api_a.call(api_a.synergies.DeleteModel, m["synergies"].DeleteModelRequest(name="learned_on_a", delete_file=True))
            try:
                api_b.call(api_b.synergies.GetModel, m["synergies"].GetModelRequest(name="learned_on_a"))
                raise AssertionError("learned_on_a still on b after its deletion through a")
            except api_b.grpc.RpcError as e:
                check(e.code() == api_b.grpc.StatusCode.NOT_FOUND, "a model deleted through a is gone on b")

            # 4. TLS terminated at the proxy.
            if tls_dir:
                creds = api.grpc.ssl_channel_credentials(open(os.path.join(tls_dir, "proxy.pem"), "rb").read())
                secure = Api(m, "127.0.0.1:%d" % ports[3], credentials=creds)
                plan = secure.call(secure.planning.Plan, demo_plan(m, "tls-plan"))
                check(plan.result.status.code == m["common"].Status.SUCCESS, "a plan over TLS through the proxy")
                secure.close()
            else:
                print("note: openssl missing, the TLS listener is not exercised")

            # 5. A replica killed mid-load: its in-flight calls fail UNAVAILABLE, retried (Plan is
            # idempotent) and answered by the other; the rest are served.
            outcomes = []
            stop = threading.Event()

            def load_worker(k):
                n = 0
                while not stop.is_set():
                    rid = "load-%d-%d" % (k, n)
                    n += 1
                    req = demo_plan(m, rid, planner="rrtstar", allowed=0.8)
                    started = time.time()
                    try:
                        # Answered: a plan result came back (RRT* may end without a solution in
                        # its 0.8 s on a loaded machine; that is the planner's answer, not a failure).
                        r, failures = call_with_retry(api, "Plan", api.planning.Plan, req)
                        ok = r.header.request_id == rid
                    except Exception as e:  # recorded, judged below
                        ok, failures = False, [str(e)]
                        print("%s: %s" % (rid, e))
                    with lock:
                        outcomes.append((rid, started, ok, failures))
            threads = [threading.Thread(target=load_worker, args=(k,)) for k in range(4)]
            for t in threads:
                t.start()
            time.sleep(2.0)
            replicas["a"].kill("KILL")
            while replicas["a"].running():
                time.sleep(0.05)
            killed_at = time.time()  # a is gone: calls started from now on cannot reach it
            time.sleep(5.0)
            stop.set()
            for t in threads:
                t.join()
            failed_codes = [f for (_, _, _, fs) in outcomes for f in fs]
            print("load: %d calls, %d failed attempts: %s" % (len(outcomes), len(failed_codes),
                                                                sorted(set(str(f) for f in failed_codes))))
            check(all(ok for (_, _, ok, _) in outcomes), "every plan of the load was answered, after retries")
            check(len(failed_codes) >= 1, "the killed replica's in-flight calls failed")
            check(all(f == api.grpc.StatusCode.UNAVAILABLE for f in failed_codes),
                  "those calls failed with UNAVAILABLE, the documented code")
            after = [o for o in outcomes if o[1] > killed_at]
            print("calls started after the kill: %d, failed attempts among them: %s" %
                  (len(after), [fs for (_, _, _, fs) in after if fs]))
            check(len(after) >= 4 and all(not fs for (_, _, _, fs) in after),
                  "calls started after the kill are served by the other replica at the first attempt")
            survivors = request_ids(replicas["b"].logs(), "Planning.Plan")
            check(all(rid in survivors for (rid, _, _, _) in after), "and b's log has each of them")
            api.close()
            api_a.close()
            api_b.close()
        except Exception:
            for n, c in list(replicas.items()) + ([("proxy", proxy)] if proxy else []):
                print("---- %s log (end)\n%s" % (n, c.logs()[-2500:]))
            raise
        finally:
            for c in list(replicas.values()) + ([proxy] if proxy else []):
                c.remove()


def case_kube_play(args):
    containers.require_podman()
    containers.require_image()
    import yaml
    with containers.TempDir("synergos-kube") as work:
        os.chmod(work, 0o755)
        m = containers.generate_client(work)
        docs = list(yaml.safe_load_all(open(os.path.join(ROOT, "deploy", "kubernetes", "synergosd.yaml"))))
        deployment = [d for d in docs if d and d.get("kind") == "Deployment"][0]
        port = containers.free_port()
        address = "127.0.0.1:%d" % port
        spec = deployment["spec"]["template"]["spec"]
        server = [c for c in spec["containers"] if c["name"] == "synergosd"][0]
        # The pod as written, except: the local image, loopback on a free port (host network, as every
        # test here), and a folder of the test for the shared model volume.
        # (and no port mappings, which podman refuses on the host network).
        server.pop("ports", None)
        server["image"] = containers.image()
        server["imagePullPolicy"] = "Never"
        for e in server.get("env", []):
            if e["name"] == "SYNERGOS_LISTEN":
                e["value"] = address
        store = os.path.join(work, "store")
        os.makedirs(store)
        os.chown(store, 10001, 10001)
        for v in spec.get("volumes", []):
            if "persistentVolumeClaim" in v:
                del v["persistentVolumeClaim"]
                v["hostPath"] = {"path": store, "type": "Directory"}
        pod = {"apiVersion": "v1", "kind": "Pod",
               "metadata": {"name": "synergosd-kube-%d" % port,
                            "labels": dict(deployment["spec"]["template"]["metadata"]["labels"])},
               "spec": spec}
        path = os.path.join(work, "pod.yaml")
        with open(path, "w") as f:
            yaml.safe_dump(pod, f)
        containers.podman("kube", "play", "--network", "host", path, timeout=300)
        try:
            containers.wait_serving(m, address, timeout=90)
            api = Api(m, address)
            plan = api.call(api.planning.Plan, demo_plan(m, "kube-plan"))
            check(plan.result.status.code == m["common"].Status.SUCCESS, "the Deployment's pod serves a plan")
            learned = api.call(api.synergies.Learn, learn_request(api, "learned_in_pod", "reach"))
            check(os.path.exists(os.path.join(store, "learned_in_pod.synm")) and learned.summary.sha256,
                  "the pod writes learned models to its model volume")
            api.close()
            ctr = "%s-synergosd" % pod["metadata"]["name"]
            uid = containers.podman("exec", ctr, "id", "-u").stdout.strip()
            check(uid == str(spec["securityContext"]["runAsUser"]), "the pod runs as the securityContext's user")
            ro = containers.podman("exec", ctr, "touch", "/usr/share/synergos/x", check=False)
            check(ro.returncode != 0 and "Read-only file system" in ro.stderr,
                  "the root file system is read-only (readOnlyRootFilesystem)")
        finally:
            containers.podman("kube", "down", path, check=False, timeout=120)

# The bound of docs/execution.md ("Supervision") for a disconnect is the 1 ms supervision tick after
# the stream breaks, asserted as 0.25 s (heartbeat 0.2 s + 0.05 s) by tests/server; here the kill,
# the kernel closing the container's socket and the server's decision cross a container boundary on
# a loaded machine: the documented 0.25 s plus as much again.
CONTAINER_REACTION_BOUND_S = 0.5


def sim_events(path, kind):
    if not os.path.exists(path):
        return []
    events = []
    for line in open(path):
        line = line.strip()
        if line:
            ev = json.loads(line)
            if ev.get("ev") == kind:
                events.append(ev)
    return events


def case_execution(args):
    containers.require_podman()
    containers.require_image()
    import signal
    cli = os.path.join(args.build_dir, "bin", "synergos")
    with containers.TempDir("synergos-execution") as work:
        os.chmod(work, 0o755)
        m = containers.generate_client(work)
        logs = os.path.join(work, "sim")
        os.makedirs(logs)
        port = containers.free_port()
        address = "127.0.0.1:%d" % port
        server = containers.Container(tag="synergos-exec", env={"SYNERGOS_LISTEN": address, "SYNERGOS_WORKERS": "2"})
        sim = None
        started = time.time()
        try:
            containers.wait_serving(m, address, container=server)
            # The simulator in its own container of the same image (the entry point runs any command).
            sim = containers.Container(
                tag="synergos-sim", mounts=["%s:/var/log/synergos-sim:U" % logs],
                args=["synergos-controller-sim", "--server", address, "--id", "left_arm", "--group", "left_arm",
                      "--rate", "125", "--initial", "home", "--log", "/var/log/synergos-sim/sim.jsonl"])
            sim_log = os.path.join(logs, "sim.jsonl")
            api = Api(m, address)
            ex = m["execution"]
            execution = m["execution_grpc"].ExecutionStub(api.channel)
            deadline = time.time() + 30
            info = None
            while time.time() < deadline:
                if not sim.running():
                    raise RuntimeError("the simulator's container exited: " + sim.logs()[-2000:])
                listed = api.call(execution.ListControllers, ex.ListControllersRequest()).controllers
                info = next((c for c in listed if c.controller_id == "left_arm" and c.last_state_age_s >= 0), None)
                if info is not None:
                    break
                time.sleep(0.1)
            check(info is not None and info.rate_hz == 125 and len(info.joint_names) == 6,
                  "the simulator in its container registers left_arm (6 joints, 125 Hz) and reports its state")
            desc = api.call(api.robot.GetRobot, m["robot"].GetRobotRequest())
            states = {s.name: dict(zip(s.values.names, s.values.positions)) for s in desc.named_states}
            home = [states["home"][j] for j in info.joint_names]
            ready = [states["ready"][j] for j in info.joint_names]
            check(max(abs(a - b) for a, b in zip(info.positions, home)) < 1e-9, "it starts at home")

            # 1. `synergos execute` from a third container: a straight path home -> ready, timed by
            # the server, streamed to the simulator's container, SUCCEEDED.
            p = containers.podman("run", "--rm", "--network=host", "--label", containers.TEST_LABEL,
                                  containers.image(), "synergos", "--server", address, "--no-progress", "--json",
                                  "execute", "--group", "left_arm", "--goal", "ready", check=False, timeout=120)
            if p.returncode != 0:
                print(p.stdout.strip()[-1500:], p.stderr.strip()[-1500:])
            status = json.loads(p.stdout)
            check(p.returncode == 0 and status.get("state") == "SUCCEEDED",
                  "`synergos execute --group left_arm --goal ready` in a container exits 0, SUCCEEDED")
            exec_id = status["execution_id"]
            after = api.call(execution.ListControllers, ex.ListControllersRequest()).controllers[0]
            err = max(abs(a - b) for a, b in zip(after.positions, ready))
            check(err <= 0.001 and after.execution_id == "",
                  "the simulator reports the goal ready (largest error %.2g rad <= 0.001) and is free again" % err)
            batches = [b for b in sim_events(sim_log, "batch") if b["exec"] == exec_id]
            points = [pt for b in batches if b["kind"] == "trajectory" for pt in b["points"]]
            expected = int(round(float(status["duration_s"]) * 125)) + 1
            check(len(points) >= 2 and abs(len(points) - expected) <= 2,
                  "the simulator's log holds the 125 Hz setpoint stream (%d points for %.3f s)" %
                  (len(points), float(status["duration_s"])))
            check(max(abs(a - b) for a, b in zip(points[-1]["q"], ready)) < 1e-6 and
                  all(abs(v) < 1e-9 for v in points[-1]["v"]) and any(b["final"] for b in batches),
                  "its last setpoint is the goal at rest, in a batch marked final")
            check(len([e for e in sim_events(sim_log, "start") if e["exec"] == exec_id]) == 1,
                  "the simulator logged the start of the execution")

            # 2. The simulator's container killed mid-execution: ABORTED, the documented reason.
            p = subprocess.run([cli, "--server", address, "--no-progress", "--json", "execute", "--group", "left_arm",
                                "--goal", "home", "--velocity-scaling", "0.2", "--no-wait"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=60)
            check(p.returncode == 0, "a slow execution ready -> home is accepted (--no-wait)")
            accepted = json.loads(p.stdout)
            exec_id = accepted["execution_id"]
            start_s = float(accepted["status"]["start_time_s"])
            duration = float(accepted["status"]["duration_s"])
            check(duration > 1.0, "it lasts %.2f s, long enough to be killed in the middle" % duration)
            watch = subprocess.Popen([cli, "--server", address, "--no-progress", "execute", "--watch", exec_id],
                                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            pid = int(containers.podman("inspect", "--format", "{{.State.Pid}}", sim.name).stdout.strip())
            comm = open("/proc/%d/comm" % pid).read().strip()
            check(comm.startswith("synergos-contro"), "the container's process is the simulator (pid %d)" % pid)
            # The server's clock is CLOCK_MONOTONIC of the host, which containers share: time.monotonic().
            time.sleep(max(0.0, start_s + 0.4 * duration - time.monotonic()))
            mid = api.call(execution.GetExecution, ex.GetExecutionRequest(execution_id=exec_id)).status
            check(mid.state == ex.ExecutionStatus.RUNNING, "the execution is RUNNING when the simulator is killed")
            killed_at = time.monotonic()
            os.kill(pid, signal.SIGKILL)
            out, _ = watch.communicate(timeout=60)
            print(out.strip()[-1500:])
            check(watch.returncode == 1 and "ABORTED" in out,
                  "`synergos execute --watch` on the host exits 1 (ABORTED)")
            final = api.call(execution.GetExecution, ex.GetExecutionRequest(execution_id=exec_id)).status
            check(final.state == ex.ExecutionStatus.ABORTED and
                  "controller 'left_arm' disconnected (its stream ended)" in final.reason,
                  "ABORTED with the documented reason: %s" % final.reason)
            reaction = final.end_time_s - killed_at
            print("kill -> abort decided: %.1f ms (bound %.0f ms)" % (1000 * reaction, 1000 * CONTAINER_REACTION_BOUND_S))
            check(0.0 <= reaction <= CONTAINER_REACTION_BOUND_S,
                  "the server decides %.1f ms after the kill (within %.0f ms)" %
                  (1000 * reaction, 1000 * CONTAINER_REACTION_BOUND_S))
            check(final.end_time_s < start_s + duration, "before the trajectory's end: it was cut short")
            deadline = time.time() + 20
            while sim.running() and time.time() < deadline:
                time.sleep(0.05)
            check(not sim.running() and sim.exit_code() == 137, "the simulator's container is gone (137, SIGKILL)")
            left = api.call(execution.ListControllers, ex.ListControllersRequest()).controllers
            check(len(left) == 0, "the killed controller is unregistered")
            containers.wait_serving(m, address, timeout=10, container=server)  # raises if not
            print("ok: synergosd is still SERVING")
            api.close()
            print("execution case: %.1f s" % (time.time() - started))
        except Exception:
            for name, c in (("synergosd", server), ("simulator", sim)):
                if c is not None:
                    print("---- %s log (end)\n%s" % (name, c.logs()[-2500:]))
            raise
        finally:
            for c in (sim, server):
                if c is not None:
                    c.remove()


CASES = {"image": case_image, "server-suite": case_server_suite, "python-client": case_python_client,
         "restart": case_restart, "replicas": case_replicas, "kube-play": case_kube_play,
         "execution": case_execution}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case", choices=sorted(CASES))
    ap.add_argument("--build-dir", default=os.path.join(ROOT, "build"))
    ap.add_argument("--server-test", default=None)
    args = ap.parse_args()
    if args.server_test is None:
        args.server_test = os.path.join(args.build_dir, "bin", "server_test")
    CASES[args.case](args)


if __name__ == "__main__":
    main()
