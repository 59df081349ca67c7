"""reproduce's progress labels: one number per stage, counted from the stages the run has."""
from weld_robot.cli.commands.reproduce import Stages, stage_labels


def test_every_stage_has_its_own_number(capsys):
    for grid, laws, n in ((True, True, 13), (True, False, 12), (False, False, 10)):
        labels = stage_labels(["reconstructed", "paper-length"], grid, laws)
        assert len(labels) == n and len(set(labels)) == n
        stage = Stages(labels)
        for label in labels:
            stage(label)
        out = capsys.readouterr().out.splitlines()
        assert out == [f"[{k}/{n}] {label}" for k, label in enumerate(labels, start=1)]
