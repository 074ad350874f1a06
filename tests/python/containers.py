"""FMU containers of the closed loop, built with fmu-manipulation-toolbox (`fmucontainer`'s
Python side), for fmpy to run: helpers, and session fixtures that conftest.py re-exports.

A container is one FMU that embeds others, links their ports and steps them with its own
fixed step. The toolbox offers two schedules: parallel (its default: every embedded FMU steps
on the values the links held at the start of the step, i.e. Jacobi; `mt=True` runs them on
threads) and sequential (the FMUs step one after the other in the order they were added, each
reading what the one before it has just produced: Gauss-Seidel).

    container = build_container(tmp_dir, sequential=True)    # from the two FMUs
    container = build_container_from_ssp(tmp_dir)             # from RehabSystem.ssp
    result = run_container(container, stop=30.0)              # fmpy.simulate_fmu, every step
"""

import shutil

import pytest
from fmpy import simulate_fmu
from fmu_manipulation_toolbox.assembly import Assembly, AssemblyNode

# conftest.py imports this module for its fixtures: take what it has only when it is used
STEP = 1e-3


def built(name):
    from conftest import built as in_target

    return in_target(name)

CONTROLLER, LEG = "RehabController.fmu", "Leg2Dof.fmu"
LEG_TO_CONTROLLER = ["q1", "q2", "dq1", "dq2", "Fh_x", "Fh_y"]
CONTROLLER_TO_LEG = ["tau1", "tau2", "q_des1", "q_des2", "dq_des1", "dq_des2"]
# what the containers expose, as (embedded FMU, port, container port)
WATCH = [
    (CONTROLLER, n, n)
    for n in ("mode", "cycle", "alpha", "beta", "e_norm", "supervisor_stop", "tau1", "tau2")
] + [(LEG, n, f"leg_{n}") for n in ("q1", "q2", "dq1", "dq2", "Fh_x", "Fh_y")]
INPUTS = [("resume", CONTROLLER, "resume")]


def _copy_fmus(directory, source=None):
    directory.mkdir(parents=True, exist_ok=True)
    for name in (CONTROLLER, LEG):
        shutil.copyfile(built(f"{source}/{name}" if source else name), directory / name)


def build_container(
    directory, *, sequential, mt=False, name=None, step_size=STEP, source=None, fmi_version=2
):
    """A container of the two FMUs (controller first), linked by the contract's names, with
    the WATCH outputs and the `resume` input at its boundary; returns the .fmu's path.
    `source` is the folder of target/fmu the two come from ("fmi3" for the FMI 3.0 ones),
    `fmi_version` the container's own interface (2 or 3)."""
    _copy_fmus(directory, source)
    name = name or ("RehabLoopSequential.fmu" if sequential else "RehabLoopParallel.fmu")
    node = AssemblyNode(
        name,
        step_size=step_size,
        mt=mt,
        sequential=sequential,
        auto_link=False,
        auto_input=False,
        auto_output=False,
    )
    node.add_fmu(CONTROLLER)
    node.add_fmu(LEG)
    for n in LEG_TO_CONTROLLER:
        node.add_link(LEG, n, CONTROLLER, n)
    for n in CONTROLLER_TO_LEG:
        node.add_link(CONTROLLER, n, LEG, n)
    for fmu, port, exposed in WATCH:
        node.add_output(fmu, port, exposed)
    for exposed, fmu, port in INPUTS:
        node.add_input(exposed, fmu, port)
    node.make_fmu(directory, fmi_version=fmi_version)
    return directory / name


def build_container_from_ssp(directory, ssp=None, step_size=STEP):
    """A container built from RehabSystem.ssp as it ships (the toolbox reads its components
    and connections; it schedules an SSP's components in parallel)."""
    directory.mkdir(parents=True, exist_ok=True)
    ssp = ssp or built("RehabSystem.ssp")
    shutil.copyfile(ssp, directory / ssp.name)
    assembly = Assembly(ssp.name, default_step_size=step_size, fmu_directory=directory)
    assembly.make_fmu()
    return directory / ssp.with_suffix(".fmu").name


def run_container(path, stop, output=None, step_size=STEP):
    """fmpy.simulate_fmu of a container, a row every step."""
    return simulate_fmu(
        str(path),
        stop_time=stop,
        step_size=step_size,
        output_interval=step_size,
        output=output,
    )


@pytest.fixture(scope="session")
def sequential_container(tmp_path_factory):
    return build_container(tmp_path_factory.mktemp("container-seq"), sequential=True)


@pytest.fixture(scope="session")
def parallel_container(tmp_path_factory):
    return build_container(tmp_path_factory.mktemp("container-par"), sequential=False)


@pytest.fixture(scope="session")
def ssp_container(tmp_path_factory):
    return build_container_from_ssp(tmp_path_factory.mktemp("container-ssp"))
