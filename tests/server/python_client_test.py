#!/usr/bin/python3
"""A client in another language: Python with Debian's python3-grpcio. Generates the Python code at
test time (grpc_tools.protoc when installed, otherwise protoc --python_out plus grpc_python_plugin),
starts the real synergosd on a free loopback port and calls Robot, Scene and Planning RPCs."""

import argparse
import importlib
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time


def generate(proto_dir, out_dir):
    protos = ["synergos/v1/%s.proto" % n for n in
              ("common", "model", "robot", "scene", "planning", "mapping", "synergies", "evaluation")]
    try:
        import grpc_tools  # noqa: F401
        cmd = [sys.executable, "-m", "grpc_tools.protoc"]
    except ImportError:
        plugin = shutil.which("grpc_python_plugin")
        if not plugin or not shutil.which("protoc"):
            sys.exit("neither grpc_tools nor protoc + grpc_python_plugin is installed")
        cmd = ["protoc", "--plugin=protoc-gen-grpc_python=" + plugin]
    subprocess.check_call(cmd + ["-I", proto_dir, "--python_out=" + out_dir,
                                 "--grpc_python_out=" + out_dir] + protos)
    for pkg in ("synergos", "synergos/v1"):
        open(os.path.join(out_dir, pkg, "__init__.py"), "a").close()


def desc_home_elbow(desc):
    """The left elbow's value in the named state `home`."""
    for state in desc.named_states:
        if state.name == "home":
            values = dict(zip(state.values.names, state.values.positions))
            return values["left_elbow_joint"]
    raise KeyError("home")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--synergosd", required=True)
    ap.add_argument("--proto-dir", required=True)
    args = ap.parse_args()

    work = tempfile.mkdtemp(prefix="synergos-py-")
    server = None
    try:
        generated = os.path.join(work, "generated")
        os.makedirs(generated)
        generate(args.proto_dir, generated)
        import grpc
        sys.path.insert(0, generated)
        common = importlib.import_module("synergos.v1.common_pb2")
        robot_pb2 = importlib.import_module("synergos.v1.robot_pb2")
        robot_grpc = importlib.import_module("synergos.v1.robot_pb2_grpc")
        scene_pb2 = importlib.import_module("synergos.v1.scene_pb2")
        scene_grpc = importlib.import_module("synergos.v1.scene_pb2_grpc")

        port_file = os.path.join(work, "port")
        models = os.path.join(work, "models")
        os.makedirs(models)
        server = subprocess.Popen([args.synergosd, "--listen", "127.0.0.1:0", "--port-file", port_file,
                                   "--models-dir", models, "--log-level", "warn"])
        deadline = time.time() + 60
        while not os.path.exists(port_file):
            if server.poll() is not None or time.time() > deadline:
                sys.exit("synergosd did not start")
            time.sleep(0.02)
        port = int(open(port_file).read())
        channel = grpc.insecure_channel("127.0.0.1:%d" % port)
        grpc.channel_ready_future(channel).result(timeout=30)

        robot = robot_grpc.RobotStub(channel)
        scene = scene_grpc.SceneStub(channel)
        header = common.RequestHeader(request_id="py-1")
        desc = robot.GetRobot(robot_pb2.GetRobotRequest(header=header), timeout=10)
        assert desc.header.request_id == "py-1", desc.header
        assert len(desc.variables) == 47, len(desc.variables)
        fk = robot.ComputeFk(robot_pb2.ComputeFkRequest(
            state=common.JointState(names=["left_elbow_joint"], positions=[1.0]),
            links=["left_flange"]), timeout=10)
        ik = robot.ComputeIk(robot_pb2.ComputeIkRequest(group="left_arm", target=fk.poses[0].pose), timeout=10)
        assert ik.status == robot_pb2.IK_SOLVED and ik.solutions, ik
        try:
            robot.GetGroup(robot_pb2.GetGroupRequest(group="nope"), timeout=10)
            sys.exit("expected NOT_FOUND")
        except grpc.RpcError as e:
            assert e.code() == grpc.StatusCode.NOT_FOUND and "group" in e.details(), e

        obj = scene_pb2.CollisionObject(
            name="py_box", pose=common.Pose(position=common.Vector3(x=1.5, y=0, z=0.5),
                                            orientation=common.Quaternion(w=2.0)),
            shapes=[scene_pb2.ObjectShape(geometry=scene_pb2.Geometry(
                box=scene_pb2.Geometry.Box(size=common.Vector3(x=0.1, y=0.1, z=0.1))))])
        diff = scene.ApplySceneDiff(scene_pb2.ApplySceneDiffRequest(
            changes=[scene_pb2.SceneChange(add=scene_pb2.SceneChange.Add(object=obj))]), timeout=10)
        got = scene.GetScene(scene_pb2.GetSceneRequest(), timeout=10)
        assert got.version == diff.version
        names = [o.name for o in got.objects]
        assert "py_box" in names, names
        box = got.objects[names.index("py_box")]
        assert abs(box.pose.orientation.w - 1.0) < 1e-12, box.pose  # normalised
        version = scene.GetSceneVersion(scene_pb2.GetSceneVersionRequest(), timeout=10)
        assert version.version == diff.version

        planning_pb2 = importlib.import_module("synergos.v1.planning_pb2")
        planning_grpc = importlib.import_module("synergos.v1.planning_pb2_grpc")
        planning = planning_grpc.PlanningStub(channel)
        plan = planning.Plan(planning_pb2.PlanRequest(
            header=common.RequestHeader(request_id="py-plan-1"), group="arms",
            goal=planning_pb2.PlanGoal(named_state="ready"), planner="rrtconnect", model="none",
            allowed_time_s=10, num_instances=2, seed=5), timeout=30)
        assert plan.header.request_id == "py-plan-1", plan.header
        assert plan.result.status.code == common.Status.SUCCESS, plan.result.status
        assert len(plan.result.trajectory.joint_names) == 12
        assert len(plan.result.trajectory.points) >= 2
        assert plan.result.seed == 5 and plan.result.scene_version == version.version
        events = list(planning.PlanWithProgress(planning_pb2.PlanRequest(
            group="left_arm", goal=planning_pb2.PlanGoal(joint_state=common.JointState(
                names=["left_elbow_joint"], positions=[desc_home_elbow(desc) + 0.05])),
            planner="rrtconnect", model="none", num_instances=1), timeout=30))
        assert events and events[-1].HasField("result"), events
        assert events[-1].result.status.code == common.Status.SUCCESS
        try:
            planning.Plan(planning_pb2.PlanRequest(group="armz", goal=planning_pb2.PlanGoal(named_state="ready")),
                          timeout=10)
            sys.exit("expected NOT_FOUND")
        except grpc.RpcError as e:
            assert e.code() == grpc.StatusCode.NOT_FOUND and "group" in e.details(), e
        print("python client: Robot, Scene and Planning RPCs OK (scene version %d, %d path points)"
              % (version.version, len(plan.result.trajectory.points)))

        server.send_signal(signal.SIGTERM)
        rc = server.wait(timeout=30)
        server = None
        assert rc == 0, "synergosd exited with %d" % rc
    finally:
        if server is not None:
            server.kill()
            server.wait()
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
