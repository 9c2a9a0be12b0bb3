"""Pure tests of mujoco_bridge.bag: writer, both readers, info, flush policy, recovery."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.highlevel import AnyReader
from rosbags.rosbag2 import Reader
from ruamel.yaml import YAML

from mujoco_bridge.bag import BagError, BagWriter, bag_info, open_messages, qos_yaml, recover_bag
from mujoco_bridge.cli.bag_cmd import register
from mujoco_bridge.cli.main import main as tfs_main

STEP = 5_000_000  # 200 Hz
QOS = qos_yaml(
    [
        {
            "history": "keep_last",
            "depth": 5,
            "reliability": "best_effort",
            "durability": "volatile",
            "deadline": {"sec": 0, "nsec": 0},
            "lifespan": {"sec": 0, "nsec": 0},
            "liveliness": "automatic",
            "liveliness_lease_duration": {"sec": 0, "nsec": 0},
            "avoid_ros_namespace_conventions": False,
        }
    ]
)


def _joint_state(ts, i: int) -> object:
    types = ts.types
    stamp = types["builtin_interfaces/msg/Time"](sec=0, nanosec=i * STEP)
    return types["sensor_msgs/msg/JointState"](
        header=types["std_msgs/msg/Header"](stamp=stamp, frame_id="base"),
        name=["hip", "knee"],
        position=np.array([float(i), -float(i)]),
        velocity=np.array([], dtype=np.float64),
        effort=np.array([], dtype=np.float64),
    )


def _record(bag: Path, n: int, flush_ns: int = 100_000_000, close: bool = True) -> BagWriter:
    """n JointState (write_msg) + n Float64 (write_raw) messages, 5 ms apart."""
    w = BagWriter(bag, flush_period_ns=flush_ns)
    js = w.add_topic("/joint_states", "sensor_msgs/msg/JointState", QOS)
    fl = w.add_topic("/effort", "std_msgs/msg/Float64")
    f64 = w.typestore.types["std_msgs/msg/Float64"]
    for i in range(1, n + 1):
        w.write_msg(js, i * STEP, _joint_state(w.typestore, i))
        w.write_raw(fl, i * STEP, w.typestore.serialize_cdr(f64(data=i / 10), "std_msgs/msg/Float64"))
    if close:
        w.close()
    return w


def _mcap_decoded(mcap: Path, topics: list[str] | None = None) -> list[tuple[str, int, object]]:
    """(topic, log_time, msg) via the mcap library's own ROS 2 decoder, in log-time order."""
    with mcap.open("rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        return [(c.topic, m.log_time, d) for _s, c, m, d in reader.iter_decoded_messages(topics=topics)]


def _mcap_messages(mcap: Path) -> list[tuple[str, int, float]]:
    return [
        (topic, ts, float(msg.position[0] if topic == "/joint_states" else msg.data))  # type: ignore[attr-defined]
        for topic, ts, msg in _mcap_decoded(mcap)
    ]


def _rosbags_messages(bag: Path) -> list[tuple[str, int, float]]:
    return [
        (topic, ts, float(msg.position[0] if topic == "/joint_states" else msg.data))  # type: ignore[attr-defined]
        for topic, _type, ts, msg in open_messages(bag)
    ]


def test_roundtrip_both_readers(tmp_path: Path) -> None:
    bag = tmp_path / "run"
    _record(bag, 50)
    ours = _rosbags_messages(bag)
    assert len(ours) == 100
    assert ours == sorted(_mcap_messages(bag / "run.mcap"), key=lambda m: (m[1], m[0] != "/joint_states"))
    # rosbags' plain Reader and AnyReader agree too, and the embedded schemas are ros2msg.
    with Reader(bag) as reader:
        assert {c.topic: c.msgcount for c in reader.connections} == {"/joint_states": 50, "/effort": 50}
    with AnyReader([bag]) as reader:
        assert reader.message_count == 100
    with (bag / "run.mcap").open("rb") as fh:
        mreader = make_reader(fh, decoder_factories=[DecoderFactory()])
        summary = mreader.get_summary()
        assert summary is not None
        assert {s.encoding for s in summary.schemas.values()} == {"ros2msg"}
        assert {c.message_encoding for c in summary.channels.values()} == {"cdr"}
        chan = next(c for c in summary.channels.values() if c.topic == "/joint_states")
        assert "best_effort" in chan.metadata["offered_qos_profiles"]
        decoded = [m.position[0] for _s, c, _m, m in mreader.iter_decoded_messages(topics=["/joint_states"])]
        assert decoded == [float(i) for i in range(1, 51)]


def test_metadata_and_info(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bag = tmp_path / "run"
    _record(bag, 20)
    meta = YAML(typ="safe").load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["version"] == 9 and meta["storage_identifier"] == "mcap"
    topics = meta["topics_with_message_count"]
    topic = next(t for t in topics if t["topic_metadata"]["name"] == "/joint_states")
    assert topic["topic_metadata"]["serialization_format"] == "cdr"
    assert topic["topic_metadata"]["offered_qos_profiles"][0]["reliability"] == "best_effort"
    assert topic["topic_metadata"]["type_description_hash"].startswith("RIHS01_")

    info = bag_info(bag)
    assert info["message_count"] == 40
    assert {t["name"]: t["count"] for t in info["topics"]} == {"/effort": 20, "/joint_states": 20}
    assert (info["start_ns"], info["end_ns"], info["duration_ns"]) == (STEP, 20 * STEP, 19 * STEP)
    assert tfs_main(["bag", "info", str(bag)]) == 0
    out = capsys.readouterr().out
    assert "Messages:          40" in out
    assert "/joint_states | Type: sensor_msgs/msg/JointState | Count: 20" in out


def test_flush_policy_kill_and_recover(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    period = 100_000_000
    live = tmp_path / "live"
    w = _record(live, 100, flush_ns=period, close=False)  # 0.5 s of data, period 0.1 s
    # "SIGKILL": copy the bag as the OS has it now, before close.
    killed = tmp_path / "killed"
    killed.mkdir()
    shutil.copy(w.mcap_path, killed / "killed.mcap")
    w.close()
    assert not (killed / "metadata.yaml").exists()

    with pytest.raises(BagError, match=r"no metadata\.yaml.*tfs bag recover"):
        bag_info(killed)
    assert tfs_main(["bag", "info", str(killed)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err

    assert tfs_main(["bag", "recover", str(killed)]) == 0
    assert "recovered" in capsys.readouterr().out
    assert (killed / "killed.mcap.damaged").stat().st_size > 0  # original kept
    got = _rosbags_messages(killed)
    full = _rosbags_messages(live)
    assert got == full[: len(got)]  # a prefix: nothing reordered or corrupted
    newest = max(ts for _t, ts, _v in got)
    assert newest >= 100 * STEP - period  # lost at most one flush period of recorded time
    by_time = sorted(got, key=lambda m: (m[1], m[0] != "/joint_states"))
    assert _mcap_messages(killed / "killed.mcap") == by_time

    # Idempotent: a good bag is left alone.
    assert tfs_main(["bag", "recover", str(killed)]) == 0
    assert "bag is fine" in capsys.readouterr().out
    assert sorted(p.name for p in killed.iterdir()) == ["killed.mcap", "killed.mcap.damaged", "metadata.yaml"]


def test_recover_torn_tail(tmp_path: Path) -> None:
    w = _record(tmp_path / "live", 300, flush_ns=50_000_000, close=False)
    data = w.mcap_path.read_bytes()  # what a SIGKILL leaves: flushed chunks only
    w.close()
    whole, torn = tmp_path / "whole", tmp_path / "torn"
    for bag, blob in ((whole, data), (torn, data[:-1500] + b"\x06\xff\xff")):
        bag.mkdir()
        (bag / f"{bag.name}.mcap").write_bytes(blob)  # torn: cut inside the last chunk, plus junk
    n_whole = recover_bag(whole).topics["/joint_states"]
    res = recover_bag(torn)
    assert res.status == "recovered" and res.dropped_bytes > 0
    msgs = list(open_messages(torn, topics=["/joint_states"]))
    assert 0 < len(msgs) < n_whole  # the torn chunk is dropped whole
    assert [m[2] for m in msgs] == [i * STEP for i in range(1, len(msgs) + 1)]  # no gaps
    assert len(_mcap_decoded(torn / "torn.mcap", ["/joint_states"])) == len(msgs)


def test_recover_truncated_with_metadata(tmp_path: Path) -> None:
    bag = tmp_path / "cut"
    _record(bag, 40)
    mcap = bag / "cut.mcap"
    mcap.write_bytes(mcap.read_bytes()[:-200])  # footer gone, metadata.yaml still there
    with pytest.raises(BagError, match="truncated MCAP"):
        bag_info(bag)
    res = recover_bag(bag)
    assert res.message_count == 80
    assert bag_info(bag)["message_count"] == 80
    assert (bag / "metadata.yaml.damaged").exists()


@pytest.mark.parametrize("case", ["missing", "empty_dir", "zero_mcap", "no_messages"])
def test_diagnoses(tmp_path: Path, case: str) -> None:
    bag = tmp_path / "b"
    if case == "empty_dir":
        bag.mkdir()
    elif case == "zero_mcap":
        bag.mkdir()
        (bag / "b.mcap").write_bytes(b"")
    elif case == "no_messages":
        with BagWriter(bag) as w:
            w.add_topic("/x", "std_msgs/msg/Float64")
    expected = {
        "missing": "does not exist",
        "empty_dir": "not a rosbag2 bag",
        "zero_mcap": "empty bag",
        "no_messages": "no messages",
    }[case]
    with pytest.raises(BagError, match=expected) as info:
        bag_info(bag)
    assert "\n" not in str(info.value)


def test_writer_rejects_unknown_type(tmp_path: Path) -> None:
    with BagWriter(tmp_path / "b") as w, pytest.raises(ValueError, match="unknown"):
        w.add_topic("/x", "my_msgs/msg/Nope")
    assert callable(register)


def test_the_packed_chunk_close_writes_the_bytes_rosbags_writes(tmp_path: Path,
                                                                monkeypatch: pytest.MonkeyPatch) -> None:
    """BagWriter's own close_chunk (message indexes packed in one call) against rosbags' original:
    the same messages give the same file, byte for byte (flushes close chunks mid-run too)."""
    from mujoco_bridge.bag import writer as writer_module

    _record(tmp_path / "ours" / "run", 300, flush_ns=200_000_000)
    monkeypatch.setattr(writer_module, "MethodType", lambda _fn, storage: storage.close_chunk)  # rosbags' own
    _record(tmp_path / "rosbags" / "run", 300, flush_ns=200_000_000)
    ours = (tmp_path / "ours" / "run" / "run.mcap").read_bytes()
    assert ours == (tmp_path / "rosbags" / "run" / "run.mcap").read_bytes()
    assert len(_rosbags_messages(tmp_path / "ours" / "run")) == 600


def _rosbags_add_connection(writer, topic, msgtype, msgdef, rihs01, qos_text):  # type: ignore[no-untyped-def]
    from mujoco_bridge.bag.writer import _parse_qos

    return writer.add_connection(topic, msgtype, msgdef=msgdef, rihs01=rihs01, serialization_format="cdr",
                                 offered_qos_profiles=list(_parse_qos(qos_text)))


@pytest.mark.parametrize("name", ["run", "a run with spaces", "x" * 90, "long name " * 12])
def test_topics_and_close_write_the_files_rosbags_writes(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                         name: str) -> None:
    """BagWriter's own add_connection (the QoS text dumped once per profile list) and close (the
    metadata dumped once) against rosbags' own: the same MCAP file and metadata.yaml, byte for
    byte; long names with spaces take rosbags' close (a value that could fold)."""
    from mujoco_bridge.bag import writer as writer_module

    _record(tmp_path / "ours" / name, 50)
    monkeypatch.setattr(writer_module, "_add_connection", _rosbags_add_connection)
    monkeypatch.setattr(writer_module, "_close_writer", lambda writer: writer.close())
    _record(tmp_path / "rosbags" / name, 50)
    for file in (f"{name}.mcap", "metadata.yaml"):
        assert (tmp_path / "ours" / name / file).read_bytes() == (tmp_path / "rosbags" / name / file).read_bytes()
    assert len(_rosbags_messages(tmp_path / "ours" / name)) == 100
