"""Tests of train_dqn.py's replay machinery: the sum tree, prioritised replay, n-step
returns, replay of failed worlds, and the quantile (--quantiles) learner (run by ctest as
python.replay)."""
import sys

import numpy as np

sys.path.insert(0, __file__.rsplit("/", 1)[0])
import train_dqn as t  # noqa: E402


def test_sum_tree_samples_in_proportion_to_priority():
    tree = t.SumTree(10)
    prio = np.arange(10, dtype=float)
    tree.set(np.arange(10), prio)
    assert abs(tree.total() - prio.sum()) < 1e-9
    u = np.random.default_rng(0).random(200_000) * tree.total()
    freq = np.bincount(tree.find(u), minlength=10) / len(u)
    assert freq[0] == 0.0, "a zero priority was sampled"
    assert np.abs(freq - prio / prio.sum()).max() < 0.005, freq


def test_sum_tree_update_with_repeated_indices_keeps_sums_consistent():
    tree = t.SumTree(6)
    tree.set(np.arange(6), np.ones(6))
    tree.set(np.array([2, 2, 5]), np.array([4.0, 4.0, 0.5]))
    assert abs(tree.total() - (4 * 1 + 4.0 + 0.5)) < 1e-9, tree.total()
    leaves = tree.tree[tree.cap:tree.cap + 6]
    assert np.allclose(leaves, [1, 1, 4, 1, 1, 0.5])


def test_prioritized_buffer_new_transitions_get_the_largest_priority_and_wrap():
    rng = np.random.default_rng(1)
    b = t.PrioritizedReplayBuffer(4, 2, alpha=0.5)
    z = np.zeros((3, 2), np.float32)
    b.add(z, z, np.arange(3), np.zeros(3), np.zeros(3))
    idx, w, _ = b.sample_prioritized(rng, 3, beta=0.4)
    assert set(idx) <= {0, 1, 2}
    b.update(np.array([0, 1, 2]), np.array([0.0, 8.0, 0.0]))  # priority (8 + 1e-3)^0.5
    b.add(z, z, np.arange(3), np.zeros(3), np.zeros(3))  # wraps: slots 3, 0, 1
    assert len(b) == 4
    leaves = b.tree.tree[b.tree.cap:b.tree.cap + 4]
    assert np.allclose(leaves[[3, 0, 1]], b.max_prio) and b.max_prio > 2.8
    assert abs(leaves[2] - 1e-3 ** 0.5) < 1e-9  # slot 2 kept its updated priority
    idx, w, batch = b.sample_prioritized(rng, 64, beta=1.0)
    assert np.all(idx < 4) and float(w.max()) == 1.0
    # the rarely drawn low-priority slot carries the largest importance weight
    if 2 in idx:
        assert float(w[idx == 2].min()) == 1.0


def test_n_step_returns_stop_at_termination_and_bootstrap_after_truncation():
    class Buf:
        def add(self, *cols):
            self.cols = cols
    g = 0.5
    ns = t.NStep(1, 3, g)
    buf = Buf()
    o = lambda v: np.array([[v]], np.float32)  # noqa: E731
    ns.add(buf, o(0), o(1), [0], [1.0], [False], [False])
    ns.add(buf, o(1), o(2), [0], [2.0], [False], [False])
    ns.add(buf, o(2), o(3), [0], [4.0], [False], [False])
    ret, disc = buf.cols[3], buf.cols[4]
    assert abs(ret[0] - (1 + 0.5 * 2 + 0.25 * 4)) < 1e-6 and abs(disc[0] - g ** 3) < 1e-9
    ns.add(buf, o(3), o(4), [0], [8.0], [True], [False])  # terminates: flush without bootstrap
    ret, disc = buf.cols[3], buf.cols[4]
    assert list(np.round(ret, 6)) == [2 + 0.5 * 4 + 0.25 * 8, 4 + 0.5 * 8, 8.0]
    assert list(disc) == [0.0, 0.0, 0.0]
    ns2 = t.NStep(1, 3, g)
    ns2.add(buf, o(0), o(1), [0], [1.0], [False], [False])
    ns2.add(buf, o(1), o(2), [0], [1.0], [False], [True])  # truncated: still bootstraps
    assert list(buf.cols[4]) == [g ** 2, g]


def test_checkpoints_from_before_a_setting_keep_the_value_they_were_trained_with():
    import dataclasses
    old = dataclasses.asdict(t.Settings(sectors=24))
    for k in ("motion_compensated", "validation_people_max", "prioritized"):
        del old[k]  # a run saved before these settings existed
    s = t.settings_of({"settings": old})
    assert s.sectors == 24 and s.motion_compensated is False and s.prioritized is False
    assert s.validation_people_max == -1
    new = dataclasses.asdict(t.Settings())
    assert t.settings_of({"settings": new}).motion_compensated is True


def test_failed_worlds_are_replayed_until_a_success_or_replay_max():
    import collections
    rng = np.random.default_rng(0)
    env = t.activeslam_py.VecEnv(1, world="", seed=1000)
    # The pool (replay_failures 0: nothing is queued): newest failures, retired by a success
    # or after replay_max replays.
    s = t.Settings(reward="goal", replay_failures=0.0, replay_pool=3, replay_max=2)
    pool, pending = collections.OrderedDict(), set()
    t.replay_failed_world(s, pool, pending, env, rng, 11, "goal")
    assert not pool
    for seed, outcome in ((12, "timeout"), (13, "collision"), (14, "collision"), (15, "collision")):
        t.replay_failed_world(s, pool, pending, env, rng, seed, outcome)
    assert list(pool.items()) == [(13, 0), (14, 0), (15, 0)]  # 12, the oldest, left
    pool[13] = 1  # replayed once, failed again: kept, now the newest
    t.replay_failed_world(s, pool, pending, env, rng, 13, "collision")
    assert list(pool.items()) == [(14, 0), (15, 0), (13, 1)]
    pool[13] = 2  # replay_max replays: retired
    t.replay_failed_world(s, pool, pending, env, rng, 13, "collision")
    t.replay_failed_world(s, pool, pending, env, rng, 14, "goal")
    assert list(pool) == [15] and env.queued == 0
    # Queueing: replay_failures 1 sends a pool world to the next reset, one copy at a time.
    s = t.Settings(reward="goal", replay_failures=1.0, replay_pool=1, replay_max=2)
    pool, pending = collections.OrderedDict(), set()
    t.replay_failed_world(s, pool, pending, env, rng, 30, "collision")
    assert list(pool.items()) == [(30, 1)] and pending == {30} and env.queued == 1
    t.replay_failed_world(s, pool, pending, env, rng, 31, "goal")  # 30 still in flight
    assert list(pool.items()) == [(30, 1)] and env.queued == 1
    # Paper reward: a collision (or the training margin) is a failure, a timeout the aim.
    paper = t.Settings(reward="paper")
    pool = collections.OrderedDict()
    t.replay_failed_world(paper, pool, set(), env, rng, 21, "timeout")
    t.replay_failed_world(paper, pool, set(), env, rng, 22, "margin")
    assert list(pool) == [22]


def test_a_rewound_replay_brings_back_the_moment_before_the_failure():
    rng = np.random.default_rng(3)
    s = t.Settings(reward="paper", replay_failures=1.0, replay_rewind_max=5)
    lengths = {len(t.rewind_prefix(s, list(range(10)), rng)) for _ in range(200)}
    assert lengths == {5, 6, 7, 8}, lengths  # the last 2..5 actions dropped
    assert t.rewind_prefix(s, [4, 7, 1], rng) in ([4], []) and t.rewind_prefix(s, [4], rng) == []
    # A failed episode in a seeded world, then a replay of it from a queued seed: the world's
    # people walk as before, so re-driving the prefix gives the same observation.
    env = t.activeslam_py.VecEnv(1, world="", reward="paper", seed=900, with_goal=False)
    seen, acts = [env.reset()[0]], []
    while True:
        a = int(rng.integers(0, t.activeslam_py.num_actions)) if len(acts) % 7 == 0 else 2
        obs, _, term, trunc, out = env.step([a])
        acts.append(a)
        if term[0] or trunc[0]:
            break
        seen.append(obs[0])
    assert out[0] == "collision" and len(acts) > 10, (out, len(acts))
    prefix = t.rewind_prefix(s, acts, rng)
    again = t.activeslam_py.VecEnv(1, world="", reward="paper", seed=5000, with_goal=False)
    again.queue_seeds([env.final_seed(0)])
    obs = again.reset()
    assert again.seed(0) == env.final_seed(0) == 900
    for a in prefix:
        obs, _, term, trunc, _ = again.step([a])
        assert not (term[0] or trunc[0])
    assert np.array_equal(obs[0], seen[len(prefix)])
    assert not np.array_equal(obs[0], seen[len(prefix) - 1])
    try:
        again.seed(1)
        raise AssertionError("an environment index out of range")
    except IndexError as e:
        assert "not in [0, 1)" in str(e)


def test_a_checkpointed_buffer_comes_back_the_same_and_old_checkpoints_still_load():
    import io
    import torch
    rng = np.random.default_rng(3)
    buf = t.ReplayBuffer(50, 6)
    for _ in range(7):  # 70 transitions into 50 slots: wrapped
        k = 10
        buf.add(rng.random((k, 6), np.float32), rng.random((k, 6), np.float32),
                rng.integers(0, 10, k), rng.random(k, np.float32), rng.random(k, np.float32))
    st = buf.state()
    assert all(isinstance(st[k], torch.Tensor) for k in ("obs", "next_obs", "actions"))
    f = io.BytesIO()
    torch.save(dict(buffer=st), f)
    f.seek(0)
    for loaded in (torch.load(f, weights_only=False)["buffer"],
                   {k: (v.numpy() if isinstance(v, torch.Tensor) else v) for k, v in st.items()}):
        again = t.ReplayBuffer(50, 6)
        again.load(loaded)
        assert (again.pos, again.full) == (buf.pos, buf.full) == (20, True)
        for k in ("obs", "next_obs", "actions", "rewards", "dones"):
            assert np.array_equal(getattr(again, k), getattr(buf, k)), k


def test_quantile_loss_learns_the_targets_quantiles():
    import torch
    torch.manual_seed(0)
    n = 8
    z = torch.zeros(1, n, requires_grad=True)
    opt = torch.optim.Adam([z], lr=0.5)
    for _ in range(3000):
        target = torch.rand(1, 64) * 100.0  # uniform on [0, 100]: quantile tau is 100 tau
        loss = t.quantile_huber_loss(z, target)
        opt.zero_grad(); loss.backward(); opt.step()
    tau = (np.arange(n) + 0.5) / n
    got = z.detach().numpy()[0]
    assert np.all(np.diff(got) > 0), got
    assert np.max(np.abs(got - 100.0 * tau)) < 4.0, got


def test_quantile_networks_act_on_the_mean_and_fold_exactly():
    import torch
    import export_onnx
    torch.manual_seed(1)
    x = torch.randn(32, 20)
    for dueling in (True, False):
        q = t.QNetwork(20, 10, 16, 8, dueling, quantiles=5)
        z = q.quantile_values(x)
        assert z.shape == (32, 10, 5)
        assert torch.allclose(q(x), z.mean(dim=2))
        assert torch.allclose(export_onnx.fold(q)(x), q(x), atol=1e-5)
        # Risk-averse: the mean of the lowest 2 of the 5, folded as exactly.
        q = t.QNetwork(20, 10, 16, 8, dueling, quantiles=5, act_quantiles=2)
        assert torch.allclose(q(x), q.quantile_values(x)[:, :, :2].mean(dim=2))
        assert torch.allclose(export_onnx.fold(q)(x), q(x), atol=1e-5)
    # Without quantiles the network is the papers' D3QN: Q = V + A - mean(A).
    q = t.QNetwork(20, 10, 16, 8, True)
    h = q.body(x)
    a = q.advantage(h)
    assert torch.allclose(q(x), q.value(h) + a - a.mean(dim=1, keepdim=True))


def test_conv_body_wraps_round_the_robot_and_folds_exactly():
    import torch
    import export_onnx
    torch.manual_seed(3)
    sectors, frames = 12, 3
    for extra in (0, 2):  # the paper's observation, and the goal's two extra inputs
        q = t.QNetwork(sectors * frames + extra, 10, 16, 8, True,
                       conv=(sectors, frames, extra, 4))
        x = torch.rand(40, sectors * frames + extra)
        x[:, sectors * frames:] = 2 * x[:, sectors * frames:] - 1  # a bearing may be negative
        flat = export_onnx.fold(q)  # 2-D convolutions, the form OpenCV runs
        assert isinstance(flat[0], export_onnx.ConvFront)
        assert torch.allclose(flat(x), q(x), atol=1e-5)
    # Sector 0 neighbours the last one: turning the scan by two sectors turns the
    # (stride-2) features by one, with nothing lost at the seam.
    scan = torch.rand(5, frames, sectors)
    a = q.body.convs(scan.reshape(5, -1)).view(5, 4, sectors // 2)
    b = q.body.convs(torch.roll(scan, 2, dims=2).reshape(5, -1)).view(5, 4, sectors // 2)
    assert torch.allclose(torch.roll(a, 1, dims=2), b, atol=1e-6)
    c = q.body.convs(torch.roll(scan, 1, dims=2).reshape(5, -1)).view(5, 4, sectors // 2)
    assert not torch.allclose(a, c, atol=1e-3)  # the check can fail: an odd turn is no shift


def test_quantile_targets_take_the_online_networks_action_for_double_q():
    import dataclasses
    import torch
    torch.manual_seed(2)
    s = dataclasses.replace(t.Settings(), algo="d3qn", quantiles=4)
    online, target = t.QNetwork(6, 10, 8, 4, True, 4), t.QNetwork(6, 10, 8, 4, True, 4)
    nxt = torch.randn(5, 6)
    rew, disc = torch.tensor([1.0, 0, 0, 2, 0]), torch.tensor([0.9, 0.9, 0, 0.9, 0.5])
    got = t.td_target(s, online, target, nxt, rew, disc)
    a = online(nxt).argmax(dim=1)
    want = rew[:, None] + disc[:, None] * target.quantile_values(nxt)[torch.arange(5), a]
    assert got.shape == (5, 4) and torch.allclose(got, want)
    assert torch.allclose(got[2], torch.zeros(4))  # a termination: the reward alone
    s = dataclasses.replace(s, algo="dqn")
    a = target(nxt).argmax(dim=1)
    want = rew[:, None] + disc[:, None] * target.quantile_values(nxt)[torch.arange(5), a]
    assert torch.allclose(t.td_target(s, online, target, nxt, rew, disc), want)


if __name__ == "__main__":
    from testing import run_tests
    run_tests(globals())
