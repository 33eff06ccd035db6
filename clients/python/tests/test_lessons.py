"""Every lesson notebook runs top to bottom against the simulated robot; an error cell (a failed assertion of
what the class should see) fails the test."""

from pathlib import Path

import nbclient
import nbformat
import pytest
from jupyter_client.manager import KernelManager

from conftest import reset

PHONE_LESSONS = {"phone", "telephone"}
LESSONS = sorted((Path(__file__).resolve().parents[3] / "lessons").glob("*/*.ipynb"))


def test_there_are_lessons_in_both_languages():
    languages = {path.parent.name for path in LESSONS}
    assert languages == {"en", "fr"} and len(LESSONS) >= 8, LESSONS
    # Each lesson in both languages.
    assert len([p for p in LESSONS if p.parent.name == "en"]) == len([p for p in LESSONS if p.parent.name == "fr"])


@pytest.mark.parametrize("lesson", LESSONS, ids=[f"{p.parent.name}/{p.stem}" for p in LESSONS])
def test_the_lesson_runs_without_an_error(lesson, request, monkeypatch, tmp_path):
    # The phone lessons need the virtual phone to follow the platform: the simulator at the wall clock's pace.
    server = request.getfixturevalue("phone_server" if lesson.stem in PHONE_LESSONS else "sim")
    reset(server.url)
    # The kernel inherits the environment: the notebook connects to this server.
    monkeypatch.setenv("CABLEBOT_URL", server.url)
    notebook = nbformat.read(lesson, as_version=4)
    # The kernel talks over Unix sockets in the test's folder, not TCP ports of its own choosing.
    kernel = KernelManager(kernel_name="python3", transport="ipc", ip=str(tmp_path / "kernel"))
    client = nbclient.NotebookClient(
        notebook, km=kernel, timeout=180, resources={"metadata": {"path": str(tmp_path)}}
    )
    client.execute()
    outputs = [output for cell in notebook.cells if cell.cell_type == "code" for output in cell.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    assert outputs, "the lesson printed nothing"
