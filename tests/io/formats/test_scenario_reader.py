import json

from igpath.io.formats.scenario_reader import read_native_scenario
from igpath.io.registry import READERS, reader_for


def test_native_scenarios_are_the_json_reader(tmp_path):
    path = tmp_path / "s.json"
    path.write_text(json.dumps({"start": [0, 0], "goal": [5, 0], "obstacles": []}))
    spec = reader_for(path)
    assert spec is READERS["scenario-json"] and not spec.geographic
    assert read_native_scenario(path).goals[0].tolist() == [5.0, 0.0]
