"""Package data paths point at the data that ships with the package, wherever the code lives."""

from pptnc_proof import paths


def test_paths_are_inside_the_package():
    """DATA_DIR, EXAMPLES_DIR and TEMPLATE_DIR are folders of the package directory."""
    for folder in (paths.DATA_DIR, paths.EXAMPLES_DIR, paths.TEMPLATE_DIR):
        assert folder.is_dir() and folder.parent == paths.PACKAGE_DIR
    assert (paths.PACKAGE_DIR / "__init__.py").is_file()


def test_the_data_each_path_promises_is_there():
    """The nine-link URDF and the registry in DATA_DIR, the bundled scenarios in EXAMPLES_DIR, templates in TEMPLATE_DIR."""
    assert (paths.DATA_DIR / "nine_link.urdf").is_file()
    assert (paths.DATA_DIR / "reconstruction.toml").is_file()
    assert (paths.EXAMPLES_DIR / "paper_2dof.toml").is_file()
    assert any(paths.TEMPLATE_DIR.glob("*.j2"))
