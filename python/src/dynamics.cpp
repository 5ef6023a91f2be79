// RNEA, CRBA, ABA, forward dynamics, G, C·q̇, friction, energy and the regressor.
#include "batch.hpp"

namespace irb140py {
namespace {

const char *const Q[1] = {"q"};
const char *const QD[1] = {"qd"};
const char *const Q_QD[2] = {"q", "qd"};
const char *const Q_QD_QDD[3] = {"q", "qd", "qdd"};
const char *const Q_QD_TAU[3] = {"q", "qd", "tau"};

nb::object rnea(const Model &m, Data &d, nb::handle q, nb::handle qd, nb::handle qdd, nb::handle gravity,
                nb::handle wrench, bool no_gravity, bool no_friction, bool no_armature, nb::handle out)
{
    const char *fn = "irb140.rnea";
    const npy_intp item[1] = {m.m.dof};
    const nb::handle args[3] = {q, qd, qdd};
    if (gravity.is_none() && wrench.is_none() && !no_gravity && !no_friction && !no_armature)
        return map_states<3>(
            fn, m, args, Q_QD_QDD, item, 1, out,
            [&](const double *const *p, double *o) { return irb140_rnea(&m.m, &d.d, p[0], p[1], p[2], o); },
            [&](size_t n, const double *const *p, double *o, int *status) {
                return irb140_rnea_batch(&m.m, batch_work(), n, p[0], p[1], p[2], o, status);
            });
    double g[3], w[6];
    irb140_rnea_options opt{};
    if (!gravity.is_none()) read_vec(gravity, 3, g, fn, "gravity"), opt.gravity = g;
    if (!wrench.is_none()) read_vec(wrench, 6, w, fn, "wrench"), opt.wrench = w;
    opt.no_gravity = no_gravity;
    opt.no_friction = no_friction;
    opt.no_armature = no_armature;
    return map_states<3>(fn, m, args, Q_QD_QDD, item, 1, out, [&](const double *const *p, double *o) {
        return irb140_rnea_ext(&m.m, &d.d, p[0], p[1], p[2], &opt, o);
    });
}

nb::object crba(const Model &m, Data &d, nb::handle q, nb::handle out)
{
    const npy_intp item[2] = {m.m.dof, m.m.dof};
    const nb::handle args[1] = {q};
    return map_states<1>(
        "irb140.crba", m, args, Q, item, 2, out,
        [&](const double *const *p, double *o) { return irb140_crba(&m.m, &d.d, p[0], o); },
        [&](size_t n, const double *const *p, double *o, int *status) {
            return irb140_crba_batch(&m.m, batch_work(), n, p[0], o, status);
        });
}

nb::object aba(const Model &m, Data &d, nb::handle q, nb::handle qd, nb::handle tau, nb::handle out)
{
    const npy_intp item[1] = {m.m.dof};
    const nb::handle args[3] = {q, qd, tau};
    return map_states<3>(
        "irb140.aba", m, args, Q_QD_TAU, item, 1, out,
        [&](const double *const *p, double *o) { return irb140_aba(&m.m, &d.d, p[0], p[1], p[2], o); },
        [&](size_t n, const double *const *p, double *o, int *status) {
            return irb140_aba_batch(&m.m, batch_work(), n, p[0], p[1], p[2], o, status);
        });
}

nb::object forward_dynamics(const Model &m, Data &d, nb::handle q, nb::handle qd, nb::handle tau, nb::handle out)
{
    const npy_intp item[1] = {m.m.dof};
    const nb::handle args[3] = {q, qd, tau};
    return map_states<3>("irb140.forward_dynamics", m, args, Q_QD_TAU, item, 1, out,
                         [&](const double *const *p, double *o) {
                             return irb140_forward_dynamics(&m.m, &d.d, p[0], p[1], p[2], o);
                         });
}

nb::object gravity(const Model &m, Data &d, nb::handle q, nb::handle out)
{
    const npy_intp item[1] = {m.m.dof};
    const nb::handle args[1] = {q};
    return map_states<1>("irb140.gravity", m, args, Q, item, 1, out,
                         [&](const double *const *p, double *o) { return irb140_gravity(&m.m, &d.d, p[0], o); });
}

nb::object coriolis(const Model &m, Data &d, nb::handle q, nb::handle qd, nb::handle out)
{
    const npy_intp item[1] = {m.m.dof};
    const nb::handle args[2] = {q, qd};
    return map_states<2>("irb140.coriolis", m, args, Q_QD, item, 1, out, [&](const double *const *p, double *o) {
        return irb140_coriolis(&m.m, &d.d, p[0], p[1], o);
    });
}

nb::object friction(const Model &m, nb::handle qd, nb::handle out)
{
    const npy_intp item[1] = {m.m.dof};
    const nb::handle args[1] = {qd};
    return map_states<1>("irb140.friction", m, args, QD, item, 1, out,
                         [&](const double *const *p, double *o) { return irb140_friction_sign(&m.m, p[0], o); });
}

nb::object energy(const Model &m, Data &d, nb::handle q, nb::handle qd, nb::handle out)
{
    static const npy_intp item[1] = {2};
    const nb::handle args[2] = {q, qd};
    return map_states<2>("irb140.energy", m, args, Q_QD, item, 1, out, [&](const double *const *p, double *o) {
        return irb140_energy(&m.m, &d.d, p[0], p[1], o, o + 1);
    });
}

nb::object regressor(const Model &m, Data &d, nb::handle q, nb::handle qd, nb::handle qdd, nb::handle out)
{
    const npy_intp item[2] = {m.m.dof, IRB140_REGRESSOR_COLS(m.m.dof)};
    const nb::handle args[3] = {q, qd, qdd};
    return map_states<3>("irb140.regressor", m, args, Q_QD_QDD, item, 2, out, [&](const double *const *p, double *o) {
        return irb140_regressor(&m.m, &d.d, p[0], p[1], p[2], o);
    });
}

}  // namespace

#define ARR "numpy.typing.ArrayLike"
#define OUT "numpy.typing.NDArray[numpy.float64] | None = None"
#define RET "numpy.typing.NDArray[numpy.float64]"
#define STATE_DOC " Each input is (dof,) for one state or (N, dof) for N states (one call, no GIL for N >= 64); " \
                  "`out`, when given, receives the result (no allocation)."

void bind_dynamics(nb::module_ &m)
{
    m.def("rnea", &rnea, nb::arg("model"), nb::arg("data"), nb::arg("q"), nb::arg("qd"), nb::arg("qdd"),
          nb::kw_only(), nb::arg("gravity") = nb::none(), nb::arg("wrench") = nb::none(), nb::arg("no_gravity") = false,
          nb::arg("no_friction") = false, nb::arg("no_armature") = false, nb::arg("out") = nb::none(),
          nb::sig("def rnea(model: Model, data: Data, q: " ARR ", qd: " ARR ", qdd: " ARR ", *, gravity: " ARR
                  " | None = None, wrench: " ARR " | None = None, no_gravity: bool = False, no_friction: bool = False, "
                  "no_armature: bool = False, out: " OUT ") -> " RET),
          "Inverse dynamics (recursive Newton-Euler): τ [N·m] = M q̈ + C q̇ + G + F(q̇) − Jᵀ w from q [rad], q̇ [rad/s], "
          "q̈ [rad/s²]. gravity (3, m/s²) replaces the model's, wrench [f; m] (N, N·m, base frame) acts on the TCP." STATE_DOC);
    m.def("crba", &crba, nb::arg("model"), nb::arg("data"), nb::arg("q"), nb::arg("out") = nb::none(),
          nb::sig("def crba(model: Model, data: Data, q: " ARR ", out: " OUT ") -> " RET),
          "Joint-space mass matrix M(q) [kg·m²] (composite rigid body algorithm, armature included), full "
          "symmetric, shape (dof, dof) or (N, dof, dof)." STATE_DOC);
    m.def("aba", &aba, nb::arg("model"), nb::arg("data"), nb::arg("q"), nb::arg("qd"), nb::arg("tau"),
          nb::arg("out") = nb::none(),
          nb::sig("def aba(model: Model, data: Data, q: " ARR ", qd: " ARR ", tau: " ARR ", out: " OUT ") -> " RET),
          "Forward dynamics by the articulated-body algorithm: q̈ [rad/s²] from q, q̇, τ [N·m]." STATE_DOC);
    m.def("forward_dynamics", &forward_dynamics, nb::arg("model"), nb::arg("data"), nb::arg("q"), nb::arg("qd"),
          nb::arg("tau"), nb::arg("out") = nb::none(),
          nb::sig("def forward_dynamics(model: Model, data: Data, q: " ARR ", qd: " ARR ", tau: " ARR ", out: " OUT ") -> " RET),
          "Forward dynamics q̈ = M⁻¹(τ − C q̇ − G − F) by CRBA and Cholesky [rad/s²]." STATE_DOC);
    m.def("gravity", &gravity, nb::arg("model"), nb::arg("data"), nb::arg("q"), nb::arg("out") = nb::none(),
          nb::sig("def gravity(model: Model, data: Data, q: " ARR ", out: " OUT ") -> " RET),
          "Gravity torques G(q) [N·m]." STATE_DOC);
    m.def("coriolis", &coriolis, nb::arg("model"), nb::arg("data"), nb::arg("q"), nb::arg("qd"), nb::arg("out") = nb::none(),
          nb::sig("def coriolis(model: Model, data: Data, q: " ARR ", qd: " ARR ", out: " OUT ") -> " RET),
          "Coriolis and centrifugal torques C(q, q̇)·q̇ [N·m] (no gravity, no friction)." STATE_DOC);
    m.def("friction", &friction, nb::arg("model"), nb::arg("qd"), nb::arg("out") = nb::none(),
          nb::sig("def friction(model: Model, qd: " ARR ", out: " OUT ") -> " RET),
          "Joint friction F(q̇) = viscous·q̇ + coulomb·sign(q̇) [N·m]." STATE_DOC);
    m.def("energy", &energy, nb::arg("model"), nb::arg("data"), nb::arg("q"), nb::arg("qd"), nb::arg("out") = nb::none(),
          nb::sig("def energy(model: Model, data: Data, q: " ARR ", qd: " ARR ", out: " OUT ") -> " RET),
          "[kinetic, potential] energy in J, shape (2,) or (N, 2)." STATE_DOC);
    m.def("regressor", &regressor, nb::arg("model"), nb::arg("data"), nb::arg("q"), nb::arg("qd"), nb::arg("qdd"),
          nb::arg("out") = nb::none(),
          nb::sig("def regressor(model: Model, data: Data, q: " ARR ", qd: " ARR ", qdd: " ARR ", out: " OUT ") -> " RET),
          "Parameter regressor Y with τ = Y π (π = model.parameters()), shape (dof, 13·dof) or (N, dof, 13·dof)." STATE_DOC);
}

}  // namespace irb140py
