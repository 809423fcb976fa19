"""Streamed signal readers and writers of a campaign (issue 13 items 1, 2 and 6's formats).

Round trips: random float32 samples written by :func:`write_signal` read back EXACTLY (as
float64) in blocks of several sizes, with the right rate and length, for every format. The
readers are also checked on files written by other writers than ours (the standard
library's ``wave`` for a 16-bit PCM WAV, h5py, npTDMS and pyuff directly), so that a bug
shared by our writer and our reader cannot hide. Then every refusal: unknown suffix, garbage
and truncated files, a NaN met while streaming, a column out of range, a missing or
disagreeing rate.
"""

from __future__ import annotations

import wave

import h5py
import numpy as np
import pytest

from gearpump.campaign import check_columns, open_signal, write_signal
from gearpump.errors import InputError

RATE = 50_000.0
N = 50_000
KEY = "runs[3].file"
FORMATS = (".wav", ".csv", ".h5", ".tdms", ".uff")


def _random(n: int, channels: int = 3, seed: int = 1) -> np.ndarray:
    rng = np.random.default_rng(seed)
    # values over several decades (and exact zeros): every digit of float32 is exercised
    data = rng.standard_normal((n, channels)) * 10.0 ** rng.integers(-6, 4, (n, channels))
    data[::997] = 0.0
    return data.astype(np.float32)


def _read_all(path, columns, block_size, rate=None):
    with open_signal(path, rate, KEY) as sig:
        blocks = list(sig.blocks(columns, block_size))
        return sig, blocks


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    """One 50 000 x 3 file per format, and the samples written."""
    folder = tmp_path_factory.mktemp("signals")
    data = _random(N)
    return data, {s: write_signal(folder / f"run{s}", data, RATE) for s in FORMATS}


@pytest.mark.parametrize("suffix", FORMATS)
@pytest.mark.parametrize("block_size", [4096, N + 7, 1000])
def test_every_format_reads_back_exactly_what_was_written(written, suffix, block_size):
    data, paths = written
    columns = [2, 0, 2]
    rate = RATE if suffix == ".csv" else None
    sig, blocks = _read_all(paths[suffix], columns, block_size, rate)
    sizes = [b.shape[0] for b in blocks]
    assert sizes[:-1] == [block_size] * (len(sizes) - 1)
    assert 0 < sizes[-1] <= block_size and sum(sizes) == N
    assert all(b.dtype == np.float64 and b.shape[1] == 3 for b in blocks)
    np.testing.assert_array_equal(np.concatenate(blocks), data[:, columns].astype(np.float64))
    assert sig.n_samples == N and sig.n_columns == 3
    # the rate: WAV and HDF5 hold it exactly, TDMS and UFF as 1/increment
    assert sig.sample_rate == pytest.approx(RATE, rel=1e-12)
    assert not list(paths[suffix].parent.glob("*.part"))


@pytest.mark.parametrize("suffix", FORMATS + (".hdf5", ".unv"))
def test_block_size_one_and_the_format_aliases(tmp_path, suffix):
    data = _random(301, channels=2, seed=7)
    path = write_signal(tmp_path / f"short{suffix}", data, 48_000.0)
    sig, blocks = _read_all(path, [1, 0], 1, 48_000.0)
    assert len(blocks) == 301 and all(b.shape == (1, 2) for b in blocks)
    np.testing.assert_array_equal(np.concatenate(blocks), data[:, [1, 0]])
    assert sig.sample_rate == pytest.approx(48_000.0, rel=1e-12)


def test_a_16_bit_pcm_wav_reads_as_value_over_full_scale(tmp_path):
    """Written with the standard library's ``wave`` (not libsndfile): k reads k / 32768."""
    ints = np.array([[0, -32768], [32767, 1], [-1, 16384], [12345, -20000]] * 100, np.int16)
    path = tmp_path / "pcm.wav"
    with wave.open(str(path), "wb") as handle:
        handle.setnchannels(2)
        handle.setsampwidth(2)
        handle.setframerate(44_100)
        handle.writeframes(ints.astype("<i2").tobytes())
    sig, blocks = _read_all(path, [0, 1], 64)
    np.testing.assert_array_equal(np.concatenate(blocks), ints / 32768.0)
    assert sig.sample_rate == 44_100.0 and sig.n_samples == 400


def test_hdf5_root_vectors_in_name_order_with_the_file_rate(tmp_path):
    path = tmp_path / "vectors.h5"
    b, a = np.arange(10.0), -np.arange(10.0) ** 2
    with h5py.File(path, "w") as handle:
        handle["b_second"] = b
        handle["a_first"] = a.astype(np.float32)
        handle.attrs["sample_rate"] = 25_600.0
    sig, blocks = _read_all(path, [0, 1], 3)
    np.testing.assert_array_equal(np.concatenate(blocks), np.column_stack([a, b]))
    assert sig.sample_rate == 25_600.0


def test_hdf5_dataset_rate_wins_over_the_file_rate(tmp_path):
    path = tmp_path / "both.h5"
    with h5py.File(path, "w") as handle:
        handle.attrs["sample_rate"] = 1_000.0
        handle.create_dataset("grp/matrix", data=np.ones((20, 2))).attrs["sample_rate"] = 2_000.0
    sig, _ = _read_all(path, [1], 8)
    assert sig.sample_rate == 2_000.0


def test_tdms_channels_of_all_groups_in_file_order_with_wf_increment(tmp_path):
    from nptdms import ChannelObject, GroupObject, TdmsWriter

    path = tmp_path / "two_groups.tdms"
    x = np.linspace(-1, 1, 33)
    props = {"wf_increment": 1 / 12_800.0, "wf_start_offset": 0.5}
    with TdmsWriter(str(path)) as writer:
        writer.write_segment([GroupObject("vib"),
                              ChannelObject("vib", "z", x, properties=props),
                              ChannelObject("vib", "y", 2 * x, properties=props),
                              GroupObject("press"),
                              ChannelObject("press", "p", 3 * x, properties=props)])
    sig, blocks = _read_all(path, [2, 0, 1], 5)
    np.testing.assert_array_equal(np.concatenate(blocks), np.column_stack([3 * x, x, 2 * x]))
    assert sig.sample_rate == pytest.approx(12_800.0, rel=1e-12) and sig.n_columns == 3


def test_uff_written_by_pyuff_itself(tmp_path):
    """pyuff's own ASCII writer keeps 12 digits of each value (%20.11e): read to 1e-11."""
    import pyuff

    path = tmp_path / "pyuff.uff"
    dt = 1 / 51_200.0
    values = [np.sin(np.arange(64) * 0.3), np.cos(np.arange(64) * 0.1) * 1e3]
    uff = pyuff.UFF(str(path))
    uff.write_sets([pyuff.prepare_58(binary=0, func_type=1, rsp_node=i + 1, rsp_dir=1,
                                     ref_node=0, ref_dir=0, data=v, x=np.arange(64) * dt,
                                     id1=f"ch{i}", rsp_ent_name="x", ref_ent_name="x",
                                     abscissa_spacing=1, abscissa_spec_data_type=17,
                                     ordinate_spec_data_type=0, orddenom_spec_data_type=0)
                    for i, v in enumerate(values)], mode="overwrite")
    sig, blocks = _read_all(path, [1, 0], 10)
    np.testing.assert_allclose(np.concatenate(blocks), np.column_stack(values[::-1]),
                               rtol=1e-11, atol=1e-14)
    assert sig.sample_rate == pytest.approx(51_200.0, rel=1e-5)  # abscissa inc: 6 digits


def test_csv_with_a_header_semicolons_and_trailing_blank_lines(tmp_path):
    path = tmp_path / "hand.csv"
    path.write_text("acc;hyd\n1.5;-2\n0.25;1e-3\n3;4\n\n\n", encoding="utf-8")
    sig, blocks = _read_all(path, [1, 0], 2, rate=10_000.0)
    np.testing.assert_array_equal(np.concatenate(blocks), [[-2, 1.5], [1e-3, 0.25], [4, 3]])
    assert sig.n_samples == 3 and sig.sample_rate == 10_000.0


def test_csv_without_a_header_counts_every_row(tmp_path):
    path = tmp_path / "plain.csv"
    path.write_text("1,2\n3,4\n5,6", encoding="utf-8")  # no final newline
    sig, blocks = _read_all(path, [0], 10, rate=1.0)
    np.testing.assert_array_equal(np.concatenate(blocks), [[1], [3], [5]])


# -- refusals
def _refusal(path, rate=None, columns=(0,), block_size=1000):
    with pytest.raises(InputError) as caught:
        with open_signal(path, rate, KEY) as sig:
            for _ in sig.blocks(list(columns), block_size):
                pass
    error = caught.value
    assert error.key == KEY and error.value == str(path)
    assert error.one_line().startswith(f'{KEY} = "')
    return error


def test_unknown_suffix_and_missing_file(tmp_path):
    path = tmp_path / "run.mat"
    path.write_bytes(b"MATLAB")
    assert "unknown signal file type" in _refusal(path).rule
    assert "no such file" in _refusal(tmp_path / "gone.wav").rule


@pytest.mark.parametrize("suffix", FORMATS)
def test_garbage_files_are_refused(tmp_path, suffix):
    path = tmp_path / f"garbage{suffix}"
    path.write_bytes(bytes(range(256)) * 8)
    _refusal(path, rate=RATE)


@pytest.mark.parametrize("suffix", FORMATS)
def test_empty_files_are_refused(tmp_path, suffix):
    path = tmp_path / f"empty{suffix}"
    path.write_bytes(b"")
    _refusal(path, rate=RATE)


@pytest.mark.parametrize("suffix", [".wav", ".h5", ".tdms", ".uff", ".csv"])
def test_truncated_files_are_refused(tmp_path, suffix):
    path = write_signal(tmp_path / f"cut{suffix}", _random(5000), RATE)
    raw = path.read_bytes()
    path.write_bytes(raw[: len(raw) // 2 + 3])
    if suffix == ".csv":  # a cut row: fewer fields in the last line
        path.write_bytes(raw[: raw.rindex(b",", 0, len(raw) // 2)])
    _refusal(path, rate=RATE, columns=(0, 1, 2))


def test_a_nan_inside_a_csv_is_refused_when_met(tmp_path):
    rows = np.arange(3000 * 2, dtype=float).reshape(3000, 2)
    lines = [f"{a:g},{b:g}" for a, b in rows]
    lines[2500] = "5000,nan"
    path = tmp_path / "nan.csv"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    met = []
    with pytest.raises(InputError) as caught:
        with open_signal(path, RATE, KEY) as sig:
            for block in sig.blocks([0, 1], 1000):
                met.append(block)
    assert len(met) == 2  # streamed: the first two blocks came before the refusal
    assert "sample 2500 of column 1" in caught.value.rule


def test_a_word_inside_a_csv_is_refused(tmp_path):
    path = tmp_path / "word.csv"
    path.write_text("1,2\n3,oops\n5,6\n", encoding="utf-8")
    assert "not a table of numbers" in _refusal(path, rate=RATE, columns=(1,)).rule


def test_columns_out_of_range(written):
    _, paths = written
    with open_signal(paths[".h5"], None, KEY) as sig:
        check_columns(sig, {"acc": 0, "hyd": 2}, lambda n: f"channels.{n}.column")
        with pytest.raises(InputError) as caught:
            check_columns(sig, {"acc": 0, "hyd": 3}, lambda n: f"channels.{n}.column")
        assert caught.value.key == "channels.hyd.column" and caught.value.value == 3
        assert "3 columns" in caught.value.rule
    assert "no column 3" in _refusal(paths[".tdms"], columns=(0, 3)).rule
    with open_signal(paths[".wav"], None, KEY) as sig:  # refused when asked, before reading
        with pytest.raises(InputError, match="no column 7"):
            sig.blocks([7], 10)


def test_the_rate_must_exist_and_agree(written, tmp_path):
    _, paths = written
    assert "carries no sample rate" in _refusal(paths[".csv"]).rule
    for suffix in (".wav", ".h5", ".tdms"):
        assert "disagrees" in _refusal(paths[suffix], rate=RATE * (1 + 1e-8)).rule
        with open_signal(paths[suffix], RATE * (1 + 1e-10), KEY) as sig:  # within 1e-9: the
            assert sig.sample_rate == RATE * (1 + 1e-10)        # manifest's, as written
    assert "disagrees" in _refusal(paths[".uff"], rate=RATE * (1 + 1e-4)).rule
    with open_signal(paths[".uff"], RATE * (1 + 1e-6), KEY) as sig:  # UFF: the manifest's
        assert sig.sample_rate == RATE * (1 + 1e-6)
    bare = tmp_path / "bare.h5"
    with h5py.File(bare, "w") as handle:
        handle["signals"] = np.ones((10, 2))
    assert "carries no sample rate" in _refusal(bare).rule
    with open_signal(bare, 1234.0, KEY) as sig:
        assert sig.sample_rate == 1234.0


def test_unequal_channel_lengths_are_refused(tmp_path):
    path = tmp_path / "ragged.h5"
    with h5py.File(path, "w") as handle:
        handle["a"] = np.ones(10)
        handle["b"] = np.ones(11)
    assert "differ in length" in _refusal(path, rate=RATE).rule


def test_a_failed_write_leaves_the_old_file_and_no_part(tmp_path):
    path = write_signal(tmp_path / "keep.wav", _random(100), RATE)
    before = path.read_bytes()
    with pytest.raises(ValueError):
        write_signal(path, _random(100), 44_100.5)  # WAV holds whole Hz only
    with pytest.raises(ValueError):
        write_signal(path, np.full((10, 1), np.nan, np.float32), RATE)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["keep.wav"]
