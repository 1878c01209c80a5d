"""The benchmark command runs, prints every stage and checks its targets."""

from tools import bench


def test_bench_prints_stages_baselines_and_verdict(capsys):
    code = bench.main(["--sizes", "96x6", "--shapes", "disk-split"])
    out = capsys.readouterr().out
    head, row = out.splitlines()[:2]
    for column in (*bench.STAGES, "total", "peak MiB", "sdf", "png", "x sdf", "x png"):
        assert column in head
    assert row.split()[1] == "disk-split"
    values = [float(v) for v in row.split()[2:]]
    assert len(values) == len(bench.STAGES) + 6 and all(v >= 0 for v in values)
    assert values[len(bench.STAGES)] > 0  # total seconds
    # 96 px is within the 256 px target, so the verdict is a pass.
    assert code == 0 and "targets met" in out
