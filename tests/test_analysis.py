import numpy as np
import pytest
from scipy import stats

from gasviz.analysis import maxwell_cdf, maxwell_ks, maxwell_pdf


def test_maxwell_law_is_normalised_and_its_cdf_integrates_it():
    v = np.linspace(0, 20, 200_001)
    p = maxwell_pdf(v, 2.0, 3.0)
    assert np.trapezoid(p, v) == pytest.approx(1.0, rel=1e-8)
    assert np.trapezoid(p[:100_001], v[:100_001]) == pytest.approx(maxwell_cdf(10.0, 2.0, 3.0), rel=1e-8)


def test_ks_distance_is_scipys_statistic():
    rng = np.random.default_rng(0)
    for n in (10, 1000):
        v = np.sqrt(rng.exponential(2.0, n))  # Maxwell with m / kT = 1
        assert maxwell_ks(v, 1.0, 1.0) == pytest.approx(
            stats.kstest(v, maxwell_cdf, args=(1.0, 1.0)).statistic, rel=1e-12
        )
        assert maxwell_ks(v, 1.0, 4.0) > maxwell_ks(v, 1.0, 1.0)  # the wrong temperature is further away
