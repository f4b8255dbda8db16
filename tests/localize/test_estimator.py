"""The Localizer keeps scikit-learn's estimator contract (issue 16, item 4)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from sklearn.base import clone
from sklearn.exceptions import NotFittedError
from sklearn.utils.estimator_checks import parametrize_with_checks
from test_localizer import BOX, synthetic_table

from simplehands.errors import ParameterError, SimpleHandsError
from simplehands.localize.localizer import Localizer, LocalizerSettings


# sklearn's generic checks draw counts 0..2 at random on few rows, so some fits hold no
# single-object grasp: the model then warns that it will never accept (a valid model).
@pytest.mark.filterwarnings("ignore::simplehands.errors.SimpleHandsWarning")
@parametrize_with_checks([Localizer(n_neighbors=3, calibration_folds=2)])
def test_sklearn_estimator_checks(estimator: Localizer, check: Any) -> None:
    check(estimator)


def test_hyperparameters_are_keywords_that_clone_and_set() -> None:
    model = Localizer(n_neighbors=9, use_actuator=False, symmetry=BOX.symmetry)
    params = model.get_params()
    assert params["n_neighbors"] == 9 and params["symmetry"] is BOX.symmetry
    twin = clone(model).set_params(threshold=0.5)
    assert twin.threshold == 0.5 and twin.n_neighbors == 9 and model.threshold == 0.9
    assert Localizer.from_settings(LocalizerSettings(n_neighbors=9)).n_neighbors == 9


def test_bad_hyperparameters_are_refused_by_fit_not_init() -> None:
    model = Localizer(n_neighbors=0)  # sklearn: __init__ stores, fit validates
    with pytest.raises(ParameterError, match="n_neighbors=0"):
        model.fit(np.zeros((4, 2)), [1, 1, 0, 0])
    with pytest.raises(ParameterError, match="n_held"):
        Localizer().fit(np.zeros((3, 2)), [1, -1, 0])


def test_predict_is_the_count_and_score_its_accuracy(tmp_path: Path) -> None:
    rng = np.random.default_rng(3)
    enc, held, final, _ = synthetic_table(600, rng=rng)
    enc_t, held_t, _, _ = synthetic_table(200, rng=rng)
    model = Localizer(use_actuator=False, symmetry=BOX.symmetry)
    with pytest.raises(NotFittedError):
        model.predict(enc_t)
    with pytest.raises(SimpleHandsError, match="not fitted"):
        model.localize(enc_t)
    assert model.fit(enc, held, final) is model
    count = model.predict(enc_t)
    np.testing.assert_array_equal(count, model.localize(enc_t).count)
    expected = np.mean(count == np.minimum(held_t, 2))
    assert model.score(enc_t, held_t) == pytest.approx(expected)
    assert model.n_features_in_ == enc.shape[1] and model.n_classes >= 1
    again = Localizer.load(model.save(tmp_path / "m.npz"), lambda meta: BOX.symmetry)
    assert again.get_params(deep=False).keys() == model.get_params(deep=False).keys()
    np.testing.assert_array_equal(again.predict(enc_t), count)


DATA = Path(__file__).parent / "data"
#: The same arrays through the same arithmetic; a last-ulp difference across CPUs in
#: the pose means' eigensolver is all that may differ.
SAME_TOL = 1e-12


def _assert_same(pred: Any, expected: Any) -> None:
    for name in ("count", "pose_class", "accept", "ambiguous"):
        np.testing.assert_array_equal(getattr(pred, name), expected[name], err_msg=name)
    for name in ("confidence", "count_confidence", "pose"):
        np.testing.assert_allclose(getattr(pred, name), expected[name], atol=SAME_TOL)


def test_a_format_2_model_saved_before_the_estimator_loads_and_predicts_the_same() -> None:
    """format2_model.npz was saved by the Localizer of commit 2a11679 (settings object,
    positional fit), with its predictions on 40 queries (format2_expected.npz)."""
    expected = np.load(DATA / "format2_expected.npz")
    model = Localizer.load(DATA / "format2_model.npz", lambda meta: BOX.symmetry)
    assert model.n_neighbors == 9 and model.use_actuator is False and model.n_classes == 3
    _assert_same(model.localize(expected["queries"]), expected)


def test_fitting_as_an_estimator_gives_the_old_model() -> None:
    """The same table and hyperparameters as the saved model: the same predictions."""
    rng = np.random.default_rng(7)
    enc, held, final, _ = synthetic_table(300, rng=rng)
    expected = np.load(DATA / "format2_expected.npz")
    model = Localizer(use_actuator=False, n_neighbors=9, symmetry=BOX.symmetry)
    _assert_same(model.fit(enc, held, final).localize(expected["queries"]), expected)
