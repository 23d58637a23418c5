# Fixtures of the module's tests: the shared meshes and the command-line tool, whose outputs
# the module must reproduce. ctest sets QMS_SHARED_MESHES_DIR and QMS_CLI (python/CMakeLists.txt).
import json
import os
import subprocess

import pytest

import quad_mesh_structure as q

HERE = os.path.dirname(os.path.abspath(__file__))
MESHES = os.environ.get("QMS_SHARED_MESHES_DIR",
                        os.path.join(HERE, "..", "..", "..", "shared", "meshes"))
CLI = os.environ.get("QMS_CLI", "")


def mesh_path(name):
    path = os.path.join(MESHES, name)
    if not os.path.exists(path):
        pytest.fail(f"shared mesh {path} is missing (set QMS_SHARED_MESHES_DIR)")
    return path


@pytest.fixture(scope="session")
def cli():
    if not CLI or not os.path.exists(CLI):
        pytest.fail("the command-line tool is not built (QMS_CLI is not set or missing): the "
                    "agreement tests need it")
    return CLI


def run_cli(cli, *args):
    r = subprocess.run([cli, *args], capture_output=True, text=True)
    assert r.returncode == 0, f"{args}: exit {r.returncode}\n{r.stderr}"
    return r


def cli_json(cli, tmp_path, *args):
    out = tmp_path / "report.json"
    run_cli(cli, *args, "--json", str(out))
    with open(out) as f:
        return json.load(f)


@pytest.fixture(scope="session")
def fertility():
    return q.read_mesh(mesh_path("fertility_3357q.off"))


@pytest.fixture(scope="session")
def botijo():
    return q.read_mesh(mesh_path("botijo_miq_qex_1056q.obj"))


@pytest.fixture(scope="session")
def duck():
    return q.read_mesh(mesh_path("duck_miq8_qex_267q.obj"))
