"""Tests of mgc.library: the instance library is found from a clone, an installed package
run in a clone, or $MGC_INSTANCES."""

from __future__ import annotations

import pytest

import mgc.library as library
from mgc.errors import InvalidArgumentError


def _fake_library(folder):
    folder.mkdir(parents=True)
    (folder / "solutions.json").write_text("{}")
    return folder


def test_the_environment_variable_comes_first(tmp_path, monkeypatch):
    lib = _fake_library(tmp_path / "mine")
    monkeypatch.setenv(library.ENVIRONMENT_VARIABLE, str(lib))
    assert library.library_path() == lib


def test_the_current_folder_is_used_when_the_package_is_installed_elsewhere(tmp_path, monkeypatch):
    monkeypatch.delenv(library.ENVIRONMENT_VARIABLE, raising=False)
    monkeypatch.setattr(library, "BESIDE_PACKAGE", tmp_path / "site-packages" / "instances")
    lib = _fake_library(tmp_path / "clone" / "instances")
    monkeypatch.chdir(tmp_path / "clone")
    assert library.find_library().resolve() == lib.resolve()


def test_no_library_is_a_clear_error(tmp_path, monkeypatch):
    monkeypatch.setenv(library.ENVIRONMENT_VARIABLE, str(tmp_path / "nowhere"))
    monkeypatch.setattr(library, "BESIDE_PACKAGE", tmp_path / "also-nowhere")
    monkeypatch.chdir(tmp_path)
    assert library.find_library() is None
    with pytest.raises(InvalidArgumentError, match="MGC_INSTANCES"):
        library.library_path()


def test_a_folder_without_solutions_does_not_count(tmp_path, monkeypatch):
    (tmp_path / "instances").mkdir()
    monkeypatch.setenv(library.ENVIRONMENT_VARIABLE, str(tmp_path / "instances"))
    monkeypatch.setattr(library, "BESIDE_PACKAGE", tmp_path / "none")
    monkeypatch.chdir(tmp_path)
    assert library.find_library() is None


def test_the_clone_is_found_from_a_folder_inside_it(tmp_path, monkeypatch):
    """Jupyter runs a notebook in notebooks/: the clone's instances/ is found from there."""
    monkeypatch.delenv(library.ENVIRONMENT_VARIABLE, raising=False)
    monkeypatch.setattr(library, "BESIDE_PACKAGE", tmp_path / "site-packages" / "instances")
    clone = tmp_path / "clone"
    lib = _fake_library(clone / "instances")
    (clone / "pyproject.toml").write_text('[project]\nname = "mgc"\nversion = "0.1.0"\n')
    (clone / "notebooks").mkdir()
    monkeypatch.chdir(clone / "notebooks")
    assert library.find_library().resolve() == lib.resolve()


def test_a_solutions_file_above_that_is_not_a_clone_is_ignored(tmp_path, monkeypatch):
    monkeypatch.delenv(library.ENVIRONMENT_VARIABLE, raising=False)
    monkeypatch.setattr(library, "BESIDE_PACKAGE", tmp_path / "site-packages" / "instances")
    _fake_library(tmp_path / "planted" / "instances")
    (tmp_path / "planted" / "pyproject.toml").write_text('[project]\nname = "other"\n')
    (tmp_path / "planted" / "work").mkdir()
    monkeypatch.chdir(tmp_path / "planted" / "work")
    assert library.find_library() is None
