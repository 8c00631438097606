#pragma once
// The runtime's general paths instead of what the generator can specialise (for tests of those
// paths, and for a user who wants them).

namespace pcdgen {

struct EmitChoices {
  // Solve the allocation (eq. 12) with the runtime's LU/SVD even where SᵀB splits into small
  // square blocks that could be inverted at generation.
  bool factorised_allocation = false;
  // Solve diag(Hs, Hr) v̇ = Sᵀτ − Q v with the runtime's solves even where Hs and Hr are diagonal
  // and diagonal_dynamics() could give v̇ in one body.
  bool solved_dynamics = false;
  // Emit every body of a stacked system unrolled, agent by agent, even where it is proved to be one
  // agent's terms that a loop over the agents can run.
  bool unrolled_agents = false;
};

}  // namespace pcdgen
