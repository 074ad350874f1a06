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
# fmpy 0.3.32 names FMI 3.0 platforms by their FMI 2.0 names, and knows no aarch64 Linux:
# these are every platform it knows
FMPY = ["darwin64", "linux64", "win32", "win64"]
FMI3 = [
    "aarch64-darwin",
    "aarch64-linux",
    "x86-windows",
    "x86_64-darwin",
    "x86_64-linux",
    "x86_64-windows",
]
# the container runtime that fmu-manipulation-toolbox 2.0 ships (tests/python/requirements.txt):
# 64-bit Linux and Windows, and an arm64-only darwin64 (no win32, no aarch64 Linux, no Intel Mac)
CONTAINER = ["darwin64", "linux64", "win64"]
CPU_TYPE_ARM64 = 0x0100000C


def folders(fmu):
    """The platform folders under binaries/ of an archive."""
    with zipfile.ZipFile(fmu) as z:
        names = [n for n in z.namelist() if n.startswith("binaries/") and not n.endswith("/")]
    return sorted({n.split("/")[1] for n in names if n.count("/") >= 2})


def test_fmpy_lists_every_platform_of_both_versions():
    for name in ("RehabController", "Leg2Dof"):
        fmi2 = built(f"{name}.fmu")
        fmi3 = built(f"fmi3/{name}.fmu")
        assert sorted(fmpy.supported_platforms(str(fmi2))) == FMPY, name
        assert sorted(fmpy.supported_platforms(str(fmi3))) == FMPY, name
        assert folders(fmi2) == FMI2 and folders(fmi3) == FMI3, name


def test_a_container_of_ours_carries_its_runtime_s_platforms_and_both_fmus_whole(
    sequential_container,
):
    container = str(sequential_container)
    assert folders(container) == CONTAINER
    assert sorted(fmpy.supported_platforms(container)) == CONTAINER
    with zipfile.ZipFile(container) as z:
        names = z.namelist()
        runtime = [n for n in names if n.startswith("binaries/darwin64/")]
        header = z.read(runtime[0])[:8]
    # a thin little-endian 64-bit Mach-O for arm64: Apple silicon only
    assert int.from_bytes(header[:4], "little") == 0xFEEDFACF
    assert int.from_bytes(header[4:8], "little") == CPU_TYPE_ARM64
    # the embedded FMUs keep every FMI 2.0 platform's binary
    for model in ("RehabController", "Leg2Dof"):
        for folder in FMI2:
            suffix = {"darwin64": "dylib", "linux64": "so"}.get(folder, "dll")
            assert any(n.endswith(f"/binaries/{folder}/{model}.{suffix}") for n in names)
