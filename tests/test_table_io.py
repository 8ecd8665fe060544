"""The text-table parser and its prefetch in a child process (the rate command's fast path)."""

from __future__ import annotations

import os

import numpy as np
import pytest

from ridecomfort import ModelError, _table_io

pytestmark = pytest.mark.skipif(not hasattr(os, "fork"), reason="prefetch needs os.fork")


def write_table(path, rows=2000):
    t = np.arange(rows) / 100.0
    data = np.column_stack([t, np.sin(t), np.cos(t), 0.1 * t])
    np.savetxt(path, data, delimiter=",", header="time,x,y,z", comments="")
    return data


def test_prefetched_table_equals_the_in_process_parse(tmp_path, monkeypatch):
    monkeypatch.setattr(_table_io, "PREFETCH_MINIMUM_BYTES", 0)
    path = tmp_path / "record.csv"
    write_table(path)
    pending = _table_io.prefetch_text_table(path)
    assert pending is not None
    header, data = pending.result()
    expected_header, expected = _table_io.read_text_table(path, str(path))
    assert header == expected_header == ["time", "x", "y", "z"]
    np.testing.assert_array_equal(data, expected)
    assert not os.path.exists(pending._target)  # the child's file is gone


def test_a_bad_file_gives_the_same_error_through_the_prefetch(tmp_path, monkeypatch):
    monkeypatch.setattr(_table_io, "PREFETCH_MINIMUM_BYTES", 0)
    path = tmp_path / "broken.csv"
    write_table(path)
    with path.open("a") as stream:
        stream.write("1.0,2.0,oops,4.0\n")
    with pytest.raises(ModelError) as direct:
        _table_io.read_text_table(path, str(path))
    pending = _table_io.prefetch_text_table(path)
    with pytest.raises(ModelError) as prefetched:
        pending.result()
    assert str(prefetched.value) == str(direct.value)


def test_small_files_and_other_formats_are_parsed_in_process(tmp_path):
    path = tmp_path / "small.csv"
    write_table(path, rows=10)
    assert _table_io.prefetch_text_table(path) is None
    assert _table_io.prefetch_text_table(tmp_path / "record.npz") is None


def test_discard_cleans_up_an_unused_prefetch(tmp_path, monkeypatch):
    monkeypatch.setattr(_table_io, "PREFETCH_MINIMUM_BYTES", 0)
    path = tmp_path / "record.csv"
    write_table(path)
    pending = _table_io.prefetch_text_table(path)
    pending.discard()
    assert not os.path.exists(pending._target)
    pending.discard()  # twice is harmless


def test_rate_command_gives_the_same_rating_with_the_prefetch(tmp_path, monkeypatch, capsys):
    import json

    from ridecomfort.cli import main

    path = tmp_path / "seat.csv"
    rows = 20000
    t = np.arange(rows) / 1000.0
    rng = np.random.default_rng(0)
    np.savetxt(
        path,
        np.column_stack([t, rng.normal(0, 0.3, (rows, 3))]),
        delimiter=",",
        header="time,x,y,z",
        comments="",
    )
    results = []
    for threshold in (10**12, 0):  # in-process, then through the child
        monkeypatch.setattr(_table_io, "PREFETCH_MINIMUM_BYTES", threshold)
        assert main(["rate", str(path), "--position", "seat", "--json"]) == 0
        results.append(json.loads(capsys.readouterr().out))
    assert results[0] == results[1]
