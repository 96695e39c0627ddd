"""DDPG's update as one compiled graph (`config.agent.compile_update`).

The eager update (agents/ddpg.py) spends about half its time outside the
matrix products: per-op overhead of elementwise ops, layer norms, autograd
bookkeeping and Adam. Here the same update (critic step, then for every
`policy_delay`-th one the actor step and the soft target update) is written
functionally, gradients by `torch.func.grad` and Adam on the optimizers' own
state tensors, so `torch.compile` fuses all of it into one graph. The
networks, optimizers, random draws and checkpoints stay the eager agent's:
an update matches the eager one to float rounding (tests/test_ddpg.py).

It needs a C++ compiler at run time (inductor's CPU backend) and compiles
for 10-80 s at the first update of a process.
"""

import shutil

import torch
from torch.func import functional_call
from torch.func import grad
from torch.nn import functional as F


# torch.compile's backend: inductor fuses the graph into C++ kernels. The
# tests trace the same graph with 'aot_eager' (no code generation), which
# checks this module's update, not inductor's kernels, in seconds.
BACKEND = 'inductor'


def compiler_available():
  """Whether inductor's CPU backend can build its kernels here."""
  return any(shutil.which(name) for name in ('c++', 'g++', 'clang++'))


def _adam_state(optimizer, params):
  """The optimizer's state tensors for `params` (read on every call: loading
  a checkpoint replaces them), created where it has not stepped yet as
  torch's Adam creates them on its first step."""
  exp_avgs, exp_avg_sqs, steps = [], [], []
  for p in params:
    state = optimizer.state[p]
    if not state:
      state['step'] = torch.zeros((), dtype=torch.float32)
      state['exp_avg'] = torch.zeros_like(p, memory_format=torch.preserve_format)
      state['exp_avg_sq'] = torch.zeros_like(p, memory_format=torch.preserve_format)
    exp_avgs.append(state['exp_avg'])
    exp_avg_sqs.append(state['exp_avg_sq'])
    steps.append(state['step'])
  return exp_avgs, exp_avg_sqs, steps


def _adam_hyperparameters(optimizer):
  group = optimizer.param_groups[0]
  if group['weight_decay'] or group['amsgrad'] or group['maximize']:
    raise ValueError('compile_update supports plain Adam only '
                     f'(weight_decay=0, amsgrad=False, maximize=False), got {group}')
  return group['lr'], group['betas'], group['eps']


def _adam_step(params, grads, exp_avgs, exp_avg_sqs, steps, lr, betas, eps):
  """torch.optim.Adam's update (no weight decay), in foreach ops."""
  beta1, beta2 = betas
  torch._foreach_add_(steps, 1)
  step = steps[0]
  torch._foreach_lerp_(exp_avgs, grads, 1 - beta1)
  torch._foreach_mul_(exp_avg_sqs, beta2)
  torch._foreach_addcmul_(exp_avg_sqs, grads, grads, 1 - beta2)
  bias_correction1 = 1 - beta1 ** step
  bias_correction2_sqrt = torch.sqrt(1 - beta2 ** step)
  denominators = torch._foreach_div(torch._foreach_sqrt(exp_avg_sqs), bias_correction2_sqrt)
  torch._foreach_add_(denominators, eps)
  updates = torch._foreach_div(exp_avgs, denominators)
  torch._foreach_mul_(updates, lr / bias_correction1)
  torch._foreach_sub_(params, updates)


class CompiledUpdate:
  """A DDPG agent's update, called as its eager one is:
  `(batch, smoothing, train_actor, delayed)` -> (critic loss, actor loss or
  None) as tensors."""

  def __init__(self, agent):
    self.agent = agent
    config = agent.config
    self.gamma, self.tau = config.gamma, config.tau
    # Detached views of the parameters: the graph updates them in place.
    self.actor = {k: p.detach() for k, p in agent.actor.named_parameters()}
    self.critics = [{k: p.detach() for k, p in m.named_parameters()}
                    for m in (agent.critic, agent.critic2) if m is not None]
    self.actor_target = {k: p.detach() for k, p in agent.actor_target.named_parameters()}
    self.critic_targets = [{k: p.detach() for k, p in m.named_parameters()}
                           for m in (agent.critic_target, agent.critic2_target)
                           if m is not None]
    self._actor_params = list(self.actor.values())
    self._critic_params = [p for c in self.critics for p in c.values()]
    self.online = self._actor_params + self._critic_params
    self.target = (list(self.actor_target.values())
                   + [p for c in self.critic_targets for p in c.values()])
    # The optimizers' state is keyed by the parameters themselves, not by the
    # detached views above.
    self._critic_opt_keys = [p for m in (agent.critic, agent.critic2) if m is not None
                               for p in m.parameters()]
    self._actor_opt_keys = list(agent.actor.parameters())
    self._compiled = torch.compile(self._step, fullgraph=True, backend=BACKEND)

  def __call__(self, batch, smoothing, train_actor, delayed):
    agent = self.agent
    critic_state = _adam_state(agent.critic_opt, self._critic_opt_keys)
    actor_state = _adam_state(agent.actor_opt, self._actor_opt_keys)
    return self._compiled(batch, smoothing, critic_state, actor_state,
                          _adam_hyperparameters(agent.critic_opt),
                          _adam_hyperparameters(agent.actor_opt),
                          train_actor, delayed)

  def _critic(self, index, params, obs, action):
    module = self.agent.critic if index == 0 else self.agent.critic2
    return functional_call(module, params, (obs, action))

  def _critic_loss(self, critics, obs, action, target_q):
    loss = F.mse_loss(self._critic(0, critics[0], obs, action), target_q)
    if len(critics) > 1:
      loss = loss + F.mse_loss(self._critic(1, critics[1], obs, action), target_q)
    return loss, loss.detach()

  def _actor_loss(self, actor, critic, obs):
    action = functional_call(self.agent.actor, actor, (obs,))
    loss = -self._critic(0, critic, obs, action).mean()
    return loss, loss.detach()

  def _step(self, batch, smoothing, critic_state, actor_state, critic_adam,
            actor_adam, train_actor, delayed):
    agent = self.agent
    obs, action, reward, discount, next_obs = batch
    next_action = functional_call(agent.actor_target, self.actor_target, (next_obs,))
    if smoothing is not None:  # target policy smoothing
      next_action = torch.maximum(torch.minimum(
          next_action + smoothing * agent._action_scale, agent._action_high),
                                  agent._action_low)
    next_q = self._critic(0, self.critic_targets[0], next_obs, next_action)
    if len(self.critic_targets) > 1:  # clipped double-Q
      next_q = torch.minimum(next_q, self._critic(1, self.critic_targets[1],
                                                  next_obs, next_action))
    target_q = reward + self.gamma * discount * next_q

    grads, critic_loss = grad(self._critic_loss, has_aux=True)(
        self.critics, obs, action, target_q)
    _adam_step(self._critic_params, [g for c in grads for g in c.values()],
               *critic_state, *critic_adam)
    if delayed:
      return critic_loss, None

    if train_actor:
      actor_grads, actor_loss = grad(self._actor_loss, has_aux=True)(
          self.actor, self.critics[0], obs)
      _adam_step(self._actor_params, list(actor_grads.values()), *actor_state, *actor_adam)
    else:
      actor_loss = self._actor_loss(self.actor, self.critics[0], obs)[1]
    torch._foreach_lerp_(self.target, self.online, self.tau)
    return critic_loss, actor_loss
