"""The `videos:` config block (leadercells.figures.video_plan): the shipped videos, errors
naming the key."""
from __future__ import annotations

import copy

import pytest
import yaml

from leadercells import ConfigError
from leadercells.figures import video_plan


@pytest.fixture
def config(config_path):
    return yaml.safe_load(config_path.read_text())


def test_the_config_loader_accepts_the_videos_block(config_path):
    # the benchmarks and the CLI read the config through load_config, which refuses unknown keys
    import leadercells

    assert "video1" in leadercells.load_config(config_path)["videos"]


def test_the_shipped_videos(config):
    plan = video_plan.video_plan(config)
    assert {name: (v.substrate, v.quantity, v.seed, v.arrows, v.leaders) for name, v in plan.items()} \
        == {"video1": ("21kPa", "vorticity", 0, True, False),
            "video2": ("33kPa", "order", 0, False, True),
            "video3": ("9.4kPa", "density_rel", 0, False, True)}
    assert plan["video2"].run == "results/substrates/runs/33kPa_seed0.nc"
    assert plan["video2"].path == "results/videos/video2.mp4"
    assert video_plan.video_plan({k: v for k, v in config.items() if k != "videos"}) == {}


@pytest.mark.parametrize("change, match", [
    ({"colour": "red"}, r"^videos\.video1\.colour: unknown key \(allowed: arrows, fps, leaders, quantity, seed, "
                         r"substrate\)$"),
    ({"substrate": "50kPa"}, r"videos.video1.substrate: '50kPa' is not run"),
    ({"seed": 6}, r"videos.video1.seed: the substrates experiment runs seeds \[0, 1, 2, 3, 4, 5\]"),
    ({"quantity": "curl"}, r"videos.video1.quantity: expected one of"),
    ({"fps": True}, r"videos.video1.fps: expected an integer >= 1"),
    ({"arrows": "yes"}, r"videos.video1.arrows: expected true or false"),
])
def test_a_bad_video_entry_names_its_key(config, change, match):
    cfg = copy.deepcopy(config)
    cfg["videos"]["video1"].update(change)
    with pytest.raises(ConfigError, match=match):
        video_plan.video_plan(cfg)


def test_no_videos_without_the_substrates_experiment(config):
    # a config that replaces the experiments keeps the default videos: block; nothing to draw
    cfg = copy.deepcopy(config)
    cfg["experiments"] = {"tiny": {"substrate": "33kPa", "seeds": 1, "hours": 2.0,
                                   "record": "snapshots"}}
    assert video_plan.video_plan(cfg) == {}
    cfg = copy.deepcopy(config)
    del cfg["videos"]["video1"]["quantity"]
    with pytest.raises(ConfigError, match=r"videos.video1.quantity: missing"):
        video_plan.video_plan(cfg)
