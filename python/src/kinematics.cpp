// FK, Jacobians and closed-form IK with configuration labels.
#include "batch.hpp"
#include <nanobind/stl/vector.h>
#include <nanobind/stl/tuple.h>

namespace irb140py {

std::string first_nonfinite(const InArray *in, const char *const *names, int count, npy_intp state, npy_intp dof)
{
    for (int k = 0; k < count; ++k)
        for (npy_intp j = 0; j < dof; ++j) {
            const double v = in[k].data[state * dof + j];
            if (!std::isfinite(v)) return std::string(names[k]) + "[" + std::to_string((long long)j) + "] = " + std::to_string(v);
        }
    return "";
}

namespace {

const char *const Q[1] = {"q"};
const char *const Q_QD[2] = {"q", "qd"};

// The batched FK's tool frames of n states, then `put` turns each into its output item; data's
// frames are the last state's, as after a loop of single calls.
template <class Put>
int fk_states(const Model &m, Data &d, size_t n, const double *q, double *o, npy_intp per, int *status, Put &&put)
{
    irb140_transform T[BATCH_CHUNK];  // n <= BATCH_CHUNK (map_states' chunks)
    const int rc = irb140_fk_batch(&m.m, batch_work(), n, q, T, status);
    for (size_t k = 0; k < n; ++k)
        if (status[k] == 0) put(T[k], o + (npy_intp)k * per);
    if (rc == 0 && n > 0) irb140_fk(&m.m, &d.d, q + (n - 1) * (size_t)m.m.dof, nullptr);
    return rc;
}

nb::object fk(const Model &m, Data &d, nb::handle q, nb::handle out)
{
    static const npy_intp item[2] = {4, 4};
    const nb::handle args[1] = {q};
    return map_states<1>(
        "irb140.fk", m, args, Q, item, 2, out,
        [&](const double *const *p, double *o) {
            irb140_transform T;
            int rc = irb140_fk(&m.m, &d.d, p[0], &T);
            if (rc == 0) transform_to_h(T, o);
            return rc;
        },
        [&](size_t n, const double *const *p, double *o, int *status) {
            return fk_states(m, d, n, p[0], o, 16, status, [](const irb140_transform &T, double *h) { transform_to_h(T, h); });
        });
}

// irb140_fk_pose() is irb140_fk() and then irb140_pose_from_transform() of the tool frame.
nb::object fk_pose(const Model &m, Data &d, nb::handle q, nb::handle out)
{
    static const npy_intp item[1] = {7};
    const nb::handle args[1] = {q};
    return map_states<1>(
        "irb140.fk_pose", m, args, Q, item, 1, out,
        [&](const double *const *p, double *o) { return irb140_fk_pose(&m.m, &d.d, p[0], o); },
        [&](size_t n, const double *const *p, double *o, int *status) {
            return fk_states(m, d, n, p[0], o, 7, status,
                             [](const irb140_transform &T, double *pose) { irb140_pose_from_transform(&T, pose); });
        });
}

nb::object jacobian(const Model &m, Data &d, nb::handle q, nb::handle out)
{
    const npy_intp item[2] = {6, m.m.dof};
    const nb::handle args[1] = {q};
    return map_states<1>("irb140.jacobian", m, args, Q, item, 2, out,
                         [&](const double *const *p, double *o) { return irb140_jacobian(&m.m, &d.d, p[0], o); });
}

nb::object pose_jacobian(const Model &m, Data &d, nb::handle q, nb::handle quat_previous, nb::handle out)
{
    double prev[4];
    const double *pp = nullptr;
    if (!quat_previous.is_none()) {
        read_vec(quat_previous, 4, prev, "irb140.pose_jacobian", "quat_previous");
        pp = prev;
    }
    const npy_intp item[2] = {7, m.m.dof};
    const nb::handle args[1] = {q};
    return map_states<1>("irb140.pose_jacobian", m, args, Q, item, 2, out, [&](const double *const *p, double *o) {
        return irb140_pose_jacobian(&m.m, &d.d, p[0], pp, o, nullptr);
    });
}

nb::object jacobian_dot_qd(const Model &m, Data &d, nb::handle q, nb::handle qd, nb::handle out)
{
    static const npy_intp item[1] = {6};
    const nb::handle args[2] = {q, qd};
    return map_states<2>("irb140.jacobian_dot_qd", m, args, Q_QD, item, 1, out, [&](const double *const *p, double *o) {
        return irb140_jacobian_dot_qd(&m.m, &d.d, p[0], p[1], o);
    });
}

// ---- IK ----------------------------------------------------------------------------------

struct IKSolution {
    irb140_ik_solution s;
    int dof;
};

std::string label_of(const irb140_ik_solution &s)
{
    return std::string(s.shoulder > 0 ? "front" : "back") + "/" + (s.elbow > 0 ? "up" : "down") + "/" +
           (s.wrist > 0 ? "noflip" : "flip");
}

/** A target: a 4x4 homogeneous matrix or a pose vector [x y z a b c d]. */
irb140_transform target_of(nb::handle target, const char *fn)
{
    InArray a = in_array(target, fn, "target");
    irb140_transform T;
    if (a.ndim == 2 && a.shape[0] == 4 && a.shape[1] == 4) {
        transform_from_h(a.data, &T);
    } else if (a.ndim == 1 && a.shape[0] == 7) {
        for (int i = 0; i < 7; ++i)
            if (!std::isfinite(a.data[i])) fail(IRB140_E_NONFINITE, fn, "target[" + std::to_string(i) + "]");
        irb140_transform_from_pose(a.data, &T);
        double nq = 0;
        for (int i = 3; i < 7; ++i) nq += a.data[i] * a.data[i];
        if (nq == 0.0) fail(IRB140_E_INVAL, fn, "target's quaternion is zero");
    } else {
        fail(IRB140_E_INVAL, fn, "target has shape " + shape_str(a.shape, a.ndim) +
                                     ", expected (4, 4) (homogeneous) or (7,) (pose [x y z a b c d])");
    }
    return T;
}

std::vector<IKSolution> ik(const Model &m, nb::handle target, nb::handle seed, bool keep_out_of_limits, bool polish,
                           double singular_tol)
{
    const char *fn = "irb140.ik";
    irb140_transform T = target_of(target, fn);
    double sd[IRB140_MAX_DOF];
    irb140_ik_options opt{};
    if (!seed.is_none()) {
        read_vec(seed, m.m.dof, sd, fn, "seed");
        opt.seed = sd;
    }
    opt.keep_out_of_limits = keep_out_of_limits;
    opt.polish = polish;
    opt.singular_tol = singular_tol;
    irb140_ik_result res;
    if (int rc = irb140_ik(&m.m, &T, &opt, &res)) {
        std::string what = rc == IRB140_E_JOINT_LIMIT
                               ? std::to_string(res.count_unfiltered) + " solutions, all outside the joint limits "
                                                                        "(keep_out_of_limits=True lists them)"
                               : "";
        fail(rc, fn, what);
    }
    std::vector<IKSolution> out;
    for (int i = 0; i < res.count; ++i) out.push_back({res.sol[i], m.m.dof});
    return out;
}

IKSolution ik_nearest(const Model &m, nb::handle target, nb::handle seed)
{
    const char *fn = "irb140.ik_nearest";
    irb140_transform T = target_of(target, fn);
    double sd[IRB140_MAX_DOF], q[IRB140_MAX_DOF];
    read_vec(seed, m.m.dof, sd, fn, "seed");
    IKSolution r{{}, m.m.dof};
    if (int rc = irb140_ik_nearest(&m.m, &T, sd, q, &r.s)) fail(rc, fn);
    return r;
}

IKSolution ik_configuration(const Model &m, nb::handle q)
{
    IKSolution r{{}, m.m.dof};
    double v[IRB140_MAX_DOF];
    read_vec(q, m.m.dof, v, "irb140.ik_configuration", "q");
    if (int rc = irb140_ik_configuration(&m.m, v, &r.s)) fail(rc, "irb140.ik_configuration");
    return r;
}

void bind_ik(nb::module_ &m)
{
    nb::class_<IKSolution>(m, "IKSolution", "One IK solution and its configuration labels (ik.h).")
        .def_prop_ro("q", [](const IKSolution &s) { return copy_vec(s.s.q, s.dof); }, "rad")
        .def_prop_ro("shoulder", [](const IKSolution &s) { return s.s.shoulder; }, "+1 front, -1 back")
        .def_prop_ro("elbow", [](const IKSolution &s) { return s.s.elbow; }, "+1 up, -1 down")
        .def_prop_ro("wrist", [](const IKSolution &s) { return s.s.wrist; }, "+1 no flip (q5 >= 0), -1 flipped")
        .def_prop_ro("cf", [](const IKSolution &s) { return std::make_tuple(s.s.cf1, s.s.cf4, s.s.cf6); },
                     "ABB's quadrant numbers floor(q / 90°) of axes 1, 4, 6")
        .def_prop_ro("label", [](const IKSolution &s) { return label_of(s.s); }, "e.g. 'front/up/noflip'")
        .def_prop_ro("within_limits", [](const IKSolution &s) { return s.s.within_limits != 0; })
        .def_prop_ro("singular", [](const IKSolution &s) { return s.s.singular; },
                     "IK_SINGULAR_WRIST | _ELBOW | _SHOULDER flags")
        .def_prop_ro("position_error", [](const IKSolution &s) { return s.s.position_error; }, "m")
        .def_prop_ro("orientation_error", [](const IKSolution &s) { return s.s.orientation_error; }, "rad")
        .def("__repr__", [](const IKSolution &s) {
            std::string q;
            for (int i = 0; i < s.dof; ++i) q += (i ? ", " : "") + std::to_string(s.s.q[i]);
            return "IKSolution(" + label_of(s.s) + ", q=[" + q + "])";
        });
    m.attr("IK_SINGULAR_WRIST") = (int)IRB140_SINGULAR_WRIST;
    m.attr("IK_SINGULAR_ELBOW") = (int)IRB140_SINGULAR_ELBOW;
    m.attr("IK_SINGULAR_SHOULDER") = (int)IRB140_SINGULAR_SHOULDER;
    m.def("ik", &ik, nb::arg("model"), nb::arg("target"), nb::arg("seed") = nb::none(),
          nb::arg("keep_out_of_limits") = false, nb::arg("polish") = false, nb::arg("singular_tol") = 0.0,
          nb::sig("def ik(model: Model, target: numpy.typing.ArrayLike, seed: numpy.typing.ArrayLike | None = None, "
                  "keep_out_of_limits: bool = False, polish: bool = False, singular_tol: float = 0.0) -> list[IKSolution]"),
          "All closed-form IK solutions for a TCP target (4x4 homogeneous, m; or pose [x y z a b c d]), ordered "
          "shoulder +1 before -1, elbow +1 before -1, wrist +1 before -1. Raises UnreachableError, JointLimitError.");
    m.def("ik_nearest", &ik_nearest, nb::arg("model"), nb::arg("target"), nb::arg("seed"),
          nb::sig("def ik_nearest(model: Model, target: numpy.typing.ArrayLike, seed: numpy.typing.ArrayLike) -> IKSolution"),
          "The solution within limits nearest `seed` (rad), Newton-polished.");
    m.def("ik_configuration", &ik_configuration, nb::arg("model"), nb::arg("q"),
          nb::sig("def ik_configuration(model: Model, q: numpy.typing.ArrayLike) -> IKSolution"),
          "Configuration labels of a joint vector (rad) without solving.");
}

}  // namespace

#define ARR "numpy.typing.ArrayLike"
#define OUT "numpy.typing.NDArray[numpy.float64] | None = None"
#define RET "numpy.typing.NDArray[numpy.float64]"

void bind_kinematics(nb::module_ &m)
{
    m.def("fk", &fk, nb::arg("model"), nb::arg("data"), nb::arg("q"), nb::arg("out") = nb::none(),
          nb::sig("def fk(model: Model, data: Data, q: " ARR ", out: " OUT ") -> " RET),
          "Forward kinematics: the TCP frame in the base frame as a 4x4 homogeneous matrix (m), shape (4, 4), "
          "or (N, 4, 4) for q of shape (N, dof) (rad). Fills data's frames.");
    m.def("fk_pose", &fk_pose, nb::arg("model"), nb::arg("data"), nb::arg("q"), nb::arg("out") = nb::none(),
          nb::sig("def fk_pose(model: Model, data: Data, q: " ARR ", out: " OUT ") -> " RET),
          "The TCP pose vector [x y z a b c d] (m; unit quaternion, scalar first), shape (7,) or (N, 7).");
    m.def("jacobian", &jacobian, nb::arg("model"), nb::arg("data"), nb::arg("q"), nb::arg("out") = nb::none(),
          nb::sig("def jacobian(model: Model, data: Data, q: " ARR ", out: " OUT ") -> " RET),
          "Geometric Jacobian of the TCP in the base frame, [v; ω] = J q̇ (m/s, rad/s), shape (6, dof) or (N, 6, dof).");
    m.def("pose_jacobian", &pose_jacobian, nb::arg("model"), nb::arg("data"), nb::arg("q"),
          nb::arg("quat_previous") = nb::none(), nb::arg("out") = nb::none(),
          nb::sig("def pose_jacobian(model: Model, data: Data, q: " ARR ", quat_previous: " ARR " | None = None, out: " OUT ") -> " RET),
          "Analytic Jacobian of the pose vector, ṗ = Jp q̇, shape (7, dof) or (N, 7, dof); the quaternion sign is "
          "taken continuous with quat_previous when given.");
    m.def("jacobian_dot_qd", &jacobian_dot_qd, nb::arg("model"), nb::arg("data"), nb::arg("q"), nb::arg("qd"),
          nb::arg("out") = nb::none(),
          nb::sig("def jacobian_dot_qd(model: Model, data: Data, q: " ARR ", qd: " ARR ", out: " OUT ") -> " RET),
          "J̇·q̇ (m/s², rad/s²): the TCP acceleration when q̈ = 0, shape (6,) or (N, 6).");
    bind_ik(m);
}

}  // namespace irb140py
