"""kanesim.anfis against `kanesim anfis train` and `kanesim anfis eval` on the same data."""

import json

import numpy as np
import pytest

import kanesim
from conftest import max_rel, read_csv


def surface():
    fy, fz = np.meshgrid(1.0 + 0.5 * np.arange(12), 2.0 + 0.4 * np.arange(10), indexing="ij")
    fy, fz = fy.ravel(), fz.ravel()
    return np.column_stack([fy, fz]), 2.0 * fy - fz + 0.1 * fy * fz


@pytest.mark.parametrize("options, flags", [
    ({"rules": "paired", "epochs": 6}, ["--rules", "paired", "--epochs", "6"]),
    ({"mfs": [3, 2], "mf": "gauss", "epochs": 4, "split": 0.7, "seed": 3},
     ["--mfs", "3,2", "--mf", "gauss", "--epochs", "4", "--split", "0.7", "--seed", "3"]),
])
def test_train_and_evaluate_equal_the_cli(cli, tmp_path, options, flags):
    x, y = surface()
    data = tmp_path / "ref.csv"
    data.write_text("fy,fz,C\n" + "".join(f"{float(a)!r},{float(b)!r},{float(c)!r}\n" for (a, b), c in zip(x, y)))
    fis_path = tmp_path / "fis.json"
    summary = json.loads(cli("anfis", "train", data, "--output", "C", "--out", fis_path, *flags))
    fis = kanesim.anfis.train(x, y, inputs=["fy", "fz"], output="C", **options)
    assert fis.to_json() + "\n" == fis_path.read_text()
    t = fis.training
    assert t["epochs"] == summary["epochs"] and t["best_epoch"] == summary["best_epoch"]
    for k in ("train_rmse", "check_rmse", "step_size"):
        assert np.array_equal(t[k], summary[k]), k
    pred_csv = tmp_path / "pred.csv"
    cli("anfis", "eval", fis_path, data, "--out", pred_csv)
    header, rows = read_csv(pred_csv)
    assert header == ["fy", "fz", "C", "C_pred"]
    loaded = kanesim.anfis.load(fis_path)
    assert loaded.training is None and loaded.inputs == ["fy", "fz"] and loaded.output == "C"
    assert max_rel(kanesim.anfis.evaluate(loaded, x), rows[:, 3]) <= 1e-15
    assert np.array_equal(fis.predict(x), kanesim.anfis.evaluate(loaded, x))


def test_training_learns_a_smooth_surface_and_errors_name_the_problem():
    x, y = surface()
    fis = kanesim.anfis.train(x, y, epochs=20, split=1.0)
    assert fis.training["train_rmse"][-1] < 1e-2 * np.std(y)
    assert fis.training["check_rmse"].size == 0
    check = (x[::7], y[::7])
    fis2 = kanesim.anfis.train(x, y, epochs=3, check=check)
    assert fis2.training["check_rmse"].size == 3
    with pytest.raises(ValueError, match="rows"):
        kanesim.anfis.train(x, y[:-1])
    with pytest.raises(ValueError, match="mf"):
        kanesim.anfis.train(x, y, mf="sigmoid")
    with pytest.raises(ValueError, match="epochs"):
        kanesim.anfis.train(x, y, epochs=0)
    with pytest.raises(ValueError, match="limit"):
        kanesim.anfis.train(np.zeros((5, 5)) + np.arange(5), np.arange(5.0), mfs=[10])
    with pytest.raises(ValueError, match="2 columns"):
        fis.predict(np.zeros((4, 3)))
    with pytest.raises(ValueError, match="finite"):
        kanesim.anfis.train(np.full((4, 2), np.nan), np.zeros(4))
    again = kanesim.anfis.Fis.from_json(fis.to_json())
    assert np.array_equal(again.predict(x), fis.predict(x))
