#!/usr/bin/python3
"""The installed milli-rio as a user outside the tree gets it: `cmake --install` into a temporary prefix,
the prefix moved elsewhere (the install is relocatable), the installed `mrio` simulating and running an
installed scenario with the installed model, and a tiny out-of-tree program (tests/consumer) built with
find_package(mrio) that streams the dataset through the pipeline and writes exactly the estimate
`mrio run` writes.

usage: cli_install_test.py CMAKE BUILD_DIR SOURCE_DIR WORK_DIR
"""
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_util import CliTest  # noqa: E402

CMAKE, BUILD, SRC, WORK = sys.argv[1], sys.argv[2], os.path.abspath(sys.argv[3]), os.path.abspath(sys.argv[4])
shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
staged, prefix = os.path.join(WORK, "staged"), os.path.join(WORK, "moved", "prefix")
T = CliTest(os.path.join(prefix, "bin", "mrio"), timeout=600)
check = T.check
# Nothing from the caller's environment may point the installed tree at the build's data.
env = {k: v for k, v in os.environ.items() if k != "MRIO_DATA_DIR"}


def sh(*cmd, **kw):
    p = subprocess.run(list(cmd), capture_output=True, text=True, timeout=600, env=kw.get("env", env))
    if kw.get("must", True) and p.returncode != 0:
        print(" ".join(cmd), "\n", p.stdout[-3000:], p.stderr[-3000:])
        T.failures.append(f"{cmd[0]} {cmd[1]} exited {p.returncode}")
        T.finish()
    return p


sh(CMAKE, "--install", BUILD, "--prefix", staged)
os.makedirs(os.path.dirname(prefix))
os.rename(staged, prefix)

for rel in ["bin/mrio", "lib/libmrio_estimator.a", "lib/libmrio_sim.a", "lib/libmrio_hardware.a",
            "include/mrio/estimator/pipeline.hpp", "include/mrio/estimator/updaters/updater.hpp",
            "include/mrio/sim/scenario.hpp", "include/mrio/hardware/tlv.hpp",
            "lib/cmake/mrio/mrioConfig.cmake", "lib/cmake/mrio/mrioTargets.cmake",
            "share/mrio/models/motion_lstm.mrio", "share/mrio/scenarios/default_fast.yaml",
            "share/mrio/scenes/mocap_lab.yaml", "share/mrio/hardware/configs/awr1843_milli_rio_20fps.cfg"]:
    check(os.path.isfile(os.path.join(prefix, rel)), f"installed {rel}")
# `mrio train-motion` runs the installed mrio-train-motion beside it (where libtorch was built), after the move
# too; mrio itself does not load libtorch (a second at every start).
if os.path.exists(os.path.join(BUILD, "bin", "mrio-train-motion")):
    check(os.path.isfile(os.path.join(prefix, "bin/mrio-train-motion")), "installed bin/mrio-train-motion")
    p = sh(T.mrio, "train-motion", "--help", must=False)
    check(p.returncode == 0 and "--scenarios" in p.stdout, f"installed mrio train-motion --help: {p.stdout[:200]}")
needed = subprocess.run(["readelf", "-d", os.path.join(prefix, "bin/mrio")], capture_output=True, text=True).stdout
check("libtorch" not in needed, "the installed mrio links libtorch")
# Private headers (yaml-cpp inside) and the source tree's data folders stay out of include/.
check(not os.path.exists(os.path.join(prefix, "include/mrio/estimator/detail")), "no detail/ headers installed")
check(not os.path.exists(os.path.join(prefix, "include/mrio/hardware/configs")), "no .cfg files under include/")
targets = open(os.path.join(prefix, "lib/cmake/mrio/mrioTargets.cmake")).read()
check(SRC not in targets and BUILD not in targets, "the exported targets name no source or build path")
check("mrio_warnings" not in targets, "the build's warning flags are not exported")

# The installed CLI on an installed scenario: the learned model comes from PREFIX/share/mrio.
ds, run = os.path.join(WORK, "ds"), os.path.join(WORK, "run")
sh(T.mrio, "simulate", os.path.join(prefix, "share/mrio/scenarios/default_fast.yaml"), "--out", ds, "--quiet")
sh(T.mrio, "run", ds, "--out", run, "--variant", "milli-rio", "--no-figures", "--quiet")
check(os.path.isfile(os.path.join(run, "milli-rio", "estimate.tum")), "installed mrio run wrote an estimate")
p = sh(T.mrio, "config", must=False)
check(p.returncode == 0 and os.path.join(prefix, "share/mrio/models/motion_lstm.mrio") in p.stdout,
      "mrio config shows the installed model")

# The Python module, where built, imported from the moved prefix finds the prefix's data.
site = os.path.join(prefix, "lib", "python3", "dist-packages")
if os.path.isdir(os.path.join(BUILD, "python")):
    p = sh(sys.executable, "-c", "import mrio; print(mrio.__file__); print(mrio.data_dir())",
           env=dict(env, PYTHONPATH=site), must=False)
    lines = p.stdout.split()
    check(p.returncode == 0 and len(lines) == 2 and lines[0].startswith(site)
          and lines[1] == os.path.join(prefix, "share", "mrio"), f"installed python module: {p.stdout} {p.stderr}")

# A project outside the tree, built against the moved prefix only.
cbuild = os.path.join(WORK, "consumer_build")
sh(CMAKE, "-S", os.path.join(SRC, "tests", "consumer"), "-B", cbuild, "-DCMAKE_BUILD_TYPE=Release",
   "-DCMAKE_PREFIX_PATH=" + prefix)
sh(CMAKE, "--build", cbuild)
consumer = os.path.join(cbuild, "consumer")
est = os.path.join(WORK, "consumer.tum")
# Not installed beside share/mrio and no MRIO_DATA_DIR: the learned model cannot be found, and it says so.
p = sh(consumer, ds, "milli-rio", est, must=False)
check(p.returncode == 1 and "MRIO_DATA_DIR" in p.stderr, f"consumer without data folder refused: {p.stderr.strip()}")
p = sh(consumer, ds, "milli-rio", est, env=dict(env, MRIO_DATA_DIR=os.path.join(prefix, "share", "mrio")),
       must=False)
check(p.returncode == 0 and "ate_rmse_m" in p.stdout, f"consumer ran: {p.stdout.strip()} {p.stderr.strip()}")
if p.returncode == 0:
    check(open(est).read() == open(os.path.join(run, "milli-rio", "estimate.tum")).read(),
          "the consumer's estimate equals mrio run's, byte for byte")
T.finish()
