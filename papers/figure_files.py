"""How the papers' plots are written: a PNG for the Markdown and a vector PDF beside it."""


def save(fig, stem, dpi=110):
    """Writes `stem`.png and `stem`.pdf from the matplotlib Figure `fig` and closes it."""
    import matplotlib.pyplot as plt

    fig.savefig(stem + ".png", dpi=dpi)
    fig.savefig(stem + ".pdf")
    plt.close(fig)
