"""Tests of the Python binding and the Gymnasium environment (run by ctest)."""
import math
import sys

import numpy as np
from gymnasium.utils.env_checker import check_env

sys.path.insert(0, __file__.rsplit("/", 1)[0])
import activeslam_env  # noqa: E402
from activeslam_env import ActiveSlamEnv, activeslam_py  # noqa: E402


def test_passes_gymnasiums_env_checker():
    check_env(ActiveSlamEnv(world="four_static"), skip_render_check=True)
    check_env(ActiveSlamEnv(world="", reward="paper", with_goal=False), skip_render_check=True)
    check_env(ActiveSlamEnv(world="", sectors=72, motion_compensated=True), skip_render_check=True)
    check_env(ActiveSlamEnv(world="", sectors=72, motion_compensated=True, sensor="camera"),
              skip_render_check=True)


def test_same_seed_same_episode_and_random_worlds_differ():
    def run(seed, world=""):
        env = ActiveSlamEnv(world=world)
        obs, _ = env.reset(seed=seed)
        trace = [obs]
        for k in range(40):
            obs, r, term, trunc, _ = env.step(k % 10)
            trace.append(obs)
            if term or trunc:
                break
        return np.concatenate(trace)
    assert np.array_equal(run(3), run(3))
    assert not np.array_equal(run(3), run(4))


def test_paper_reward_and_collision():
    env = ActiveSlamEnv(world="two_static", reward="paper")
    env.reset(seed=1)
    # Straight ahead at 0.4 m/s: v cos(0) dt = 0.08 per step, till the cylinder ends it.
    total, steps = 0.0, 0
    while True:
        obs, r, term, trunc, info = env.step(2)
        steps += 1
        if term or trunc:
            break
        assert math.isclose(r, 0.08, rel_tol=1e-9)
    assert term and not trunc and info["outcome"] == "collision" and r == -10.0


def test_vector_env_steps_many_and_auto_resets():
    vec = activeslam_py.VecEnv(4, world="four_static", seed=10)
    obs = vec.reset()
    assert obs.shape == (4, 24 * 3 + 2)
    done_any = False
    for _ in range(100):
        obs, rew, term, trunc, outcomes = vec.step([2, 2, 7, 7])
        assert obs.shape == (4, 74) and rew.shape == (4,) and len(outcomes) == 4
        for i in np.flatnonzero(term | trunc):
            assert outcomes[i] in ("collision", "goal", "timeout")
            # The finished episode's last frame differs from the next episode's first.
            assert not np.array_equal(vec.final_observation(int(i)), obs[i])
        done_any |= bool(term.any() or trunc.any())
    assert done_any  # straight ahead collides within 100 steps, and the env went on


def test_vector_env_elements_are_their_own():
    # Different random worlds and actions give different rewards in each slot (a stride-0
    # array once made every slot read the last environment's value).
    vec = activeslam_py.VecEnv(3, world="", seed=10**9)
    vec.reset()
    _, rew, term, trunc, _ = vec.step([0, 2, 4])
    assert rew.strides == (8,) and term.strides == (1,) and trunc.strides == (1,)
    assert len(set(rew.tolist())) == 3
    for i, seed in enumerate(range(10**9, 10**9 + 3)):
        env = activeslam_py.Env(world="")
        obs = env.reset(seed)
        assert obs.strides == (4,) and len(set(obs.tolist())) > 3
        assert np.array_equal(obs, activeslam_py.VecEnv(1, world="", seed=seed).reset()[0])
        assert env.step([0, 2, 4][i])[1] == rew[i]


def test_queued_seeds_replay_a_world_before_fresh_ones():
    # A trainer replays a world it failed on by queueing the finished episode's seed.
    vec = activeslam_py.VecEnv(2, world="", seed=500)
    first = vec.reset()
    assert vec.queued == 0
    for _ in range(600):
        _, _, term, trunc, _ = vec.step([0, 9])
        if (term | trunc).any():
            break
    i = int(np.flatnonzero(term | trunc)[0])
    fresh_next = 502 + int((term | trunc).sum())  # those resets took fresh seeds
    assert vec.final_seed(i) in (500, 501)
    queued = [vec.final_seed(i), 7]
    vec.queue_seeds(queued)
    assert vec.queued == 2
    fresh = [activeslam_py.Env(world="").reset(k) for k in (vec.final_seed(i), 7)]
    seen, seeds = [], []
    for _ in range(2000):
        obs, _, term, trunc, _ = vec.step([0, 9])
        for j in np.flatnonzero(term | trunc):
            seen.append(obs[j])
            seeds.append(vec.seed(int(j)))  # the world the reset took
        if len(seen) >= 3:
            break
    assert vec.queued == 0
    # The two queued worlds come first, in order, as a fresh reset with those seeds gives them;
    # then the fresh seeds go on where they left off.
    assert np.array_equal(seen[0], fresh[0]) and np.array_equal(seen[1], fresh[1])
    assert np.array_equal(seen[2], activeslam_py.Env(world="").reset(fresh_next))
    assert seeds[:3] == queued + [fresh_next], (seeds, queued, fresh_next)
    assert not np.array_equal(first[0], first[1])
    try:
        activeslam_py.VecEnv(1, world="", seed=1).final_seed(0)
        raise AssertionError("a seed before any episode finished")
    except RuntimeError as e:
        assert "has not finished" in str(e)
    try:
        vec.seed(2)
        raise AssertionError("an environment index out of range")
    except IndexError as e:
        assert "not in [0, 2)" in str(e), str(e)


def test_frame_offsets_reach_back_that_many_steps():
    # Frames 0, 2 and 5 steps back: after 6 steps the last block is the frame of step 1, which
    # a consecutive stack of 6 holds as its oldest block.
    spaced = activeslam_py.VecEnv(1, world="four_static", sectors=8, stack=3, seed=3,
                                  with_goal=False, reward="paper", frame_offsets=[0, 2, 5])
    full = activeslam_py.VecEnv(1, world="four_static", sectors=8, stack=6, seed=3,
                                with_goal=False, reward="paper")
    a, b = spaced.reset(), full.reset()
    assert a.shape == (1, 24) and b.shape == (1, 48)
    for _ in range(6):
        a, b = spaced.step([2])[0], full.step([2])[0]
    for k, back in enumerate((0, 2, 5)):
        assert np.array_equal(a[0, 8 * k:8 * k + 8], b[0, 8 * back:8 * back + 8])
    assert not np.array_equal(a[0, :8], a[0, 16:])  # the robot moved: the frames differ
    try:
        activeslam_py.VecEnv(1, world="", stack=3, frame_offsets=[0, 2])
        raise AssertionError("accepted 2 offsets for 3 frames")
    except ValueError as e:
        assert "frame_offsets" in str(e)


def test_clip_range_reaches_the_observation():
    # The same seed's scan read through a 3.5 m and a 12 m clip: every sector agrees once
    # both are turned back into metres and clipped at 3.5 m, and some sector sees past 3.5 m.
    near, far = (activeslam_py.VecEnv(1, world="four_static", sectors=36, stack=1, seed=5,
                                      with_goal=False, reward="paper", clip_range_m=c).reset()[0]
                 for c in (3.5, 12.0))
    assert np.allclose(near * 3.5, np.minimum(far * 12.0, 3.5), atol=1e-5)
    assert (far * 12.0 > 3.6).any() and (near == 1.0).any()
    try:
        activeslam_py.VecEnv(1, world="", clip_range_m=-1.0)
        raise AssertionError("accepted a negative clip range")
    except ValueError as e:
        assert "clip_range_m -1" in str(e)


def test_person_route_length_reaches_the_world_generator():
    # People on the same seed's worlds walk shorter routes: they turn round within the first
    # 100 steps somewhere, so some observation differs; a bad value is refused by name.
    def run(**random_world):
        vec = activeslam_py.VecEnv(8, world="", seed=5, random_world=dict(people_min=1, **random_world))
        return np.concatenate([vec.reset()] + [vec.step([2] * 8)[0] for _ in range(100)])
    assert np.array_equal(run(), run(person_route_half_min_m=1.0))
    assert not np.array_equal(run(), run(person_route_half_min_m=0.3))
    try:
        run(person_route_half_min_m=0.0)
        raise AssertionError("accepted a zero route")
    except ValueError as e:
        assert "person_route_half_min_m" in str(e)


def test_the_action_table_is_chosen_by_name():
    assert activeslam_py.action_sets == ("paper", "wait")
    paper, wait = activeslam_py.actions_of("paper"), activeslam_py.actions_of("wait")
    assert len(paper) == 10 and wait[:10] == paper
    assert wait[10] == (0.0, 0.0) and wait[11] == (0.0, math.pi / 4) and wait[12] == (0.0, -math.pi / 4)
    env = ActiveSlamEnv(world="two_static", reward="paper", with_goal=False, actions="wait")
    assert env.action_space.n == 13 and env.actions == wait
    check_env(env, skip_render_check=True)
    env.reset(seed=1)
    # Stop and turn in place: v = 0, so the paper reward v cos(omega) dt is 0, no collision.
    for a in (10, 10, 11, 12):
        _, r, term, trunc, info = env.step(a)
        assert r == 0.0 and not term and not trunc and info["outcome"] == "running", (a, r, info)
    vec = activeslam_py.VecEnv(2, world="two_static", reward="paper", with_goal=False, actions="wait")
    assert vec.num_actions == 13 and vec.actions == wait and vec.action_set == "wait"
    vec.reset()
    assert list(vec.step([10, 12])[1]) == [0.0, 0.0]
    default = activeslam_py.VecEnv(2, world="two_static")
    assert default.num_actions == 10 and default.action_set == "paper" and default.actions == paper
    default.reset()
    try:
        default.step([10, 0])
        raise AssertionError("the paper's table took action 10")
    except IndexError as e:
        assert str(e) == "action index 10 is not in [0, 10) (action set 'paper')", str(e)
    for make in (lambda: activeslam_py.Env(actions="stop"), lambda: activeslam_py.VecEnv(1, actions="stop"),
                 lambda: activeslam_py.actions_of("stop")):
        try:
            make()
            raise AssertionError("an unknown action set was accepted")
        except ValueError as e:
            assert str(e) == "unknown action set 'stop' (paper or wait)", str(e)


def test_world_and_reward_params_reach_the_env():
    """random_world and reward_params go through a vector of one: with the defaults it plays
    the one-robot env's episode, and its worlds are those of VecEnv's params."""
    def trace(**kw):
        env = ActiveSlamEnv(world="", sectors=72, motion_compensated=True, **kw)
        obs, _ = env.reset(seed=5)
        out, rews = [obs], []
        for k in range(300):
            obs, r, term, trunc, info = env.step(k % 10)
            out.append(obs); rews.append(r)
            if term or trunc:
                return np.concatenate(out), rews, info["outcome"]
        return np.concatenate(out), rews, ""
    plain = trace()
    via_vec = trace(reward_params=dict(activeslam_py.default_reward_params))
    assert np.array_equal(plain[0], via_vec[0]) and plain[1] == via_vec[1] and plain[2] == via_vec[2]
    harsher = trace(reward_params=dict(collision_penalty=-3.0, step_cost=-0.5))
    assert harsher[1] != plain[1]
    # Two to three people in every world: its observations differ from the default world's.
    crowded = trace(random_world=dict(people_min=2, people_max=3))
    assert not np.array_equal(crowded[0][:len(plain[0])], plain[0][:len(crowded[0])])
    check_env(ActiveSlamEnv(world="", sectors=72, motion_compensated=True,
                            random_world=dict(people_min=1, people_max=2)), skip_render_check=True)
    try:
        ActiveSlamEnv(random_world=dict(people=3))
        raise AssertionError("accepted an unknown random-world key")
    except ValueError as e:
        assert "people" in str(e), str(e)


def test_bad_input_is_a_clear_error():
    env = ActiveSlamEnv(world="four_static")
    env.reset(seed=0)
    for bad in (10, -1):
        try:
            env.step(bad)
            raise AssertionError("accepted action %d" % bad)
        except (IndexError, ValueError) as e:
            assert "action index" in str(e)
    try:
        ActiveSlamEnv(world="/nonexistent.yaml")
        raise AssertionError("accepted a missing world")
    except ValueError as e:
        assert "/nonexistent.yaml" in str(e)


if __name__ == "__main__":
    from testing import run_tests
    run_tests(globals())
