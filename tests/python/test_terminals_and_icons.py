"""terminalsAndIcons/ of both FMUs: valid against the FMI 3.0 schema fmpy ships, terminals that
group the contract (the leg's state, the interaction force, the command) on the side their
direction says, an icon that draws each terminal where the XML places it; and both FMUs pass
fmpy's validation and fmu-manipulation-toolbox's `fmutool -check` with them."""

import io
import pathlib
import subprocess
import sys
import zipfile

import fmpy
import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu
from lxml import etree
from PIL import Image

from conftest import built

MODELS = ["RehabController", "Leg2Dof"]
SCHEMA = pathlib.Path(fmpy.__file__).parent / "schema" / "fmi3" / "fmi3TerminalsAndIcons.xsd"
CONTRACT = {
    "legState": ["q1", "q2", "dq1", "dq2"],
    "interactionForce": ["Fh_x", "Fh_y"],
    "command": ["tau1", "tau2", "q_des1", "q_des2", "dq_des1", "dq_des2"],
}


def read(model, name):
    with zipfile.ZipFile(built(f"{model}.fmu")) as z:
        return z.read(f"terminalsAndIcons/{name}")


@pytest.mark.parametrize("model", MODELS)
def test_the_terminals_are_valid_and_group_the_contract(model):
    doc = etree.fromstring(read(model, "terminalsAndIcons.xml"))
    schema = etree.XMLSchema(etree.parse(str(SCHEMA)))
    assert schema.validate(doc), schema.error_log
    terminals = {t.get("name"): t for t in doc.iter("Terminal")}
    assert {
        n: [m.get("variableName") for m in t.iter("TerminalMemberVariable")]
        for n, t in terminals.items()
    } == CONTRACT
    md = read_model_description(str(built(f"{model}.fmu")))
    causality = {v.name: v.causality for v in md.modelVariables}
    for name, t in terminals.items():
        kinds = {causality[m.get("variableName")] for m in t.iter("TerminalMemberVariable")}
        assert len(kinds) == 1, (name, kinds)
        x1 = float(t.find("TerminalGraphicalRepresentation").get("x1"))
        # inputs on the left edge, outputs on the right
        assert (x1 < 0) == (kinds == {"input"}), (name, kinds, x1)
        assert t.get("matchingRule") == "plug"
    inputs = {"RehabController": {"legState", "interactionForce"}, "Leg2Dof": {"command"}}
    assert {
        n for n, t in terminals.items()
        if causality[t.find("TerminalMemberVariable").get("variableName")] == "input"
    } == inputs[model]


@pytest.mark.parametrize("model", MODELS)
def test_the_icon_draws_each_terminal_where_the_xml_places_it(model):
    doc = etree.fromstring(read(model, "terminalsAndIcons.xml"))
    icon = Image.open(io.BytesIO(read(model, "icon.png")))
    assert icon.size == (200, 200) and icon.mode == "RGBA"
    pixels = np.asarray(icon)
    system = doc.find("GraphicalRepresentation/CoordinateSystem")
    x0, y_top = float(system.get("x1")), float(system.get("y2"))
    for t in doc.iter("Terminal"):
        g = t.find("TerminalGraphicalRepresentation")
        cx = (float(g.get("x1")) + float(g.get("x2"))) / 2 - x0
        cy = y_top - (float(g.get("y1")) + float(g.get("y2"))) / 2
        color = [int(c) for c in g.get("defaultConnectionColor").split()]
        assert list(pixels[int(cy), int(cx)]) == color + [255], t.get("name")
        # and the terminal's own icon is there, in its colour
        own = np.asarray(Image.open(io.BytesIO(read(model, g.get("iconBaseName") + ".png"))))
        assert list(own[8, 8]) == color + [255]


@pytest.mark.parametrize("model", MODELS)
def test_fmpy_finds_no_problem(model):
    assert validate_fmu(str(built(f"{model}.fmu"))) == []


@pytest.mark.parametrize("model", MODELS)
def test_fmutool_check_is_clean(model):
    fmutool = pathlib.Path(sys.executable).parent / "fmutool"
    r = subprocess.run(
        [str(fmutool), "-input", str(built(f"{model}.fmu")), "-check"],
        capture_output=True,
        text=True,
    )
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    assert "compliant with FMI-2.0" in out and "No semantic error" in out, out
    assert "ERROR" not in out and "WARNING" not in out, out
