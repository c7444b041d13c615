#!/usr/bin/python3
"""A drop-in for synergosd that runs it in the Synergos image: takes synergosd's flags, mounts the
host paths they name (models folder, port file's folder, data folder, configuration file, scene
file) into the container and becomes `podman run --rm --network=host ...`, so SIGTERM reaches the
server (podman's signal proxy) and the exit status is the server's. The integration suites of
tests/server run against the image through it (SYNERGOS_TEST_SYNERGOSD, --synergosd)."""

import os
import sys
import uuid

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import containers  # noqa: E402


def main(argv):
    mounts, env, flags = [], {}, []
    i = 0
    while i < len(argv):
        flag = argv[i]
        value = argv[i + 1] if i + 1 < len(argv) else None
        if flag == "--models-dir":
            mounts += ["-v", "%s:%s:U" % (os.path.abspath(value), containers.MODELS_DIR)]
            flags += [flag, containers.MODELS_DIR]
            i += 2
        elif flag == "--port-file":
            host = os.path.abspath(value)
            mounts += ["-v", "%s:/run/synergos/port:U" % os.path.dirname(host)]
            env["SYNERGOS_PORT_FILE"] = "/run/synergos/port/" + os.path.basename(host)
            i += 2
        elif flag == "--data-dir":
            mounts += ["-v", "%s:/srv/synergos/data:ro" % os.path.abspath(value)]
            flags += [flag, "/srv/synergos/data"]
            i += 2
        elif flag == "--config":
            mounts += ["-v", "%s:/etc/synergos/synergosd.json:ro" % os.path.abspath(value)]
            i += 2  # the entry point reads the mounted file
        elif flag == "--scene" and value is not None and os.path.isfile(value):
            mounts += ["-v", "%s:/etc/synergos/scene.json:ro" % os.path.abspath(value)]
            flags += [flag, "/etc/synergos/scene.json"]
            i += 2
        else:
            flags.append(flag)
            i += 1
    name = "synergos-test-" + uuid.uuid4().hex[:10]
    cmd = containers.podman_cmd() + ["run", "--rm", "--network=host", "--name", name,
                                      "--label", containers.TEST_LABEL,
                                      # podman runs HEALTHCHECKs from systemd timers, absent on a build
                                      # host; the `restart` case runs the image's check by hand.
                                      "--health-cmd", "none"] + mounts
    for k, v in sorted(env.items()):
        cmd += ["-e", "%s=%s" % (k, v)]
    cmd += [containers.image()] + flags
    os.environ["CONTAINERS_CONF"] = containers.containers_conf()
    os.execvp(cmd[0], cmd)


if __name__ == "__main__":
    main(sys.argv[1:])
