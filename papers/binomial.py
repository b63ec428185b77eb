"""Binomial confidence intervals for the rates reported in papers/ (scipy's beta quantiles)."""


def clopper_pearson(k, n, level=0.95):
    """The exact (Clopper-Pearson) interval for the rate of k events in n trials."""
    from scipy.stats import beta
    if n == 0:
        return 0.0, 1.0
    a = (1 - level) / 2
    lo = 0.0 if k == 0 else beta.ppf(a, k, n - k + 1)
    hi = 1.0 if k == n else beta.ppf(1 - a, k + 1, n - k)
    return float(lo), float(hi)
