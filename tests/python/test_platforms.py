"""Every archive names every platform it carries to fmpy, and a container of ours carries the
platforms its own runtime was built for.

fmpy reads an FMU's platforms from its `binaries/` folders (`fmpy.supported_platforms`); on a
Windows desktop or a Mac it refuses an FMU whose list lacks the machine's platform ("the
current platform is not supported by the FMU"). fmu-manipulation-toolbox's container is an
FMU of its own: its binary is the toolbox's container runtime, which loads the embedded FMUs'
binaries for the same platform; so a container of ours runs only where that runtime was
built, whatever our FMUs carry."""

import zipfile

import fmpy
from conftest import built

FMI2 = ["darwin64", "linux64", "win32", "win64"]
FMI3 = [
    "aarch64-darwin",
    "aarch64-linux",
    "x86-windows",
    "x86_64-darwin",
    "x86_64-linux",
    "x86_64-windows",
]
# the container runtime that fmu-manipulation-toolbox 2.0 ships (tests/python/requirements.txt)
CONTAINER = ["linux64", "win32", "win64"]


def folders(fmu):
    """The platform folders under binaries/ of an archive."""
    with zipfile.ZipFile(fmu) as z:
        return sorted({n.split("/")[1] for n in z.namelist() if n.startswith("binaries/") and n.count("/") >= 2 and not n.endswith("/")})


def test_fmpy_lists_every_platform_of_both_versions():
    for name in ("RehabController", "Leg2Dof"):
        fmi2 = built(f"{name}.fmu")
        fmi3 = built(f"fmi3/{name}.fmu")
        assert sorted(fmpy.supported_platforms(str(fmi2))) == FMI2, name
        assert sorted(fmpy.supported_platforms(str(fmi3))) == FMI3, name
        assert folders(fmi2) == FMI2 and folders(fmi3) == FMI3, name


def test_a_container_of_ours_carries_its_runtime_s_platforms_and_both_fmus_whole(
    sequential_container,
):
    container = str(sequential_container)
    assert folders(container) == CONTAINER
    assert sorted(fmpy.supported_platforms(container)) == CONTAINER
    # the embedded FMUs keep every platform's binary
    with zipfile.ZipFile(container) as z:
        embedded = [n for n in z.namelist() if n.endswith("/binaries/win64/RehabController.dll")
                    or n.endswith("/binaries/darwin64/Leg2Dof.dylib")]
    assert len(embedded) == 2, embedded
