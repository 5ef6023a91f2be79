// irb140.Program (a program of moves) and irb140.Trajectory (built, checked, sampled).
#include "common.hpp"
#include "trajectory.hpp"
#include <cmath>
#include <cstring>
#include <optional>

namespace irb140py {
namespace {

const char *move_type_name(int type)
{
    static const char *const names[] = {"?", "MoveJ", "MoveL", "MoveC", "Circle", "WaitTime", "Fourier"};
    return type >= 1 && type <= 6 ? names[type] : "?";
}

Program program_load(const std::string &path)
{
    Program r;
    irb140_error err{};
    if (int rc = irb140_program_load(path.c_str(), &r.p, &err)) fail_detail(rc, "irb140.Program.load", err);
    return r;
}

Program program_from_string(const std::string &text, const std::string &name)
{
    Program r;
    irb140_error err{};
    if (int rc = irb140_program_load_string(text.data(), text.size(), name.c_str(), &r.p, &err))
        fail_detail(rc, "irb140.Program.from_string", err);
    return r;
}

nb::list program_moves(const Program &s)
{
    nb::list out;
    for (int i = 0; i < s.p.count; ++i) {
        const irb140_move &mv = s.p.move[i];
        nb::dict d;
        d["type"] = move_type_name(mv.type);
        d["name"] = std::string(mv.name);
        d["line"] = mv.line;
        d["duration"] = mv.duration;
        d["speed"] = mv.speed;
        out.append(d);
    }
    return out;
}

void bind_program(nb::module_ &m)
{
    nb::class_<Program>(m, "Program",
                        "A program of RAPID-style moves (docs/trajectory-program.md, format irb140-program/1).")
        .def_static("load", &program_load, nb::arg("path"),
                    "Load a program file; errors name the file, line, key path and reason.")
        .def_static("from_string", &program_from_string, nb::arg("text"), nb::arg("name") = "<string>")
        .def_static("thesis", [](bool waits) { Program r; irb140_program_thesis(&r.p, waits); return r; },
                    nb::arg("waits") = true,
                    "The thesis test trajectory (three circles; 20 s with the two 1 s waits, 18 s without).")
        .def_prop_ro("name", [](const Program &s) { return std::string(s.p.name); })
        .def_prop_ro("file", [](const Program &s) { return std::string(s.p.file); })
        .def_prop_ro("moves", &program_moves, "The moves: type, name, line, duration [s], speed [m/s].")
        .def("__len__", [](const Program &s) { return s.p.count; })
        .def("__getstate__", [](const Program &s) { return nb::bytes((const char *)&s.p, sizeof s.p); })
        .def("__setstate__", [](Program &s, nb::bytes b) {
            if (b.size() != sizeof s.p) fail(IRB140_E_INVAL, "irb140.Program.__setstate__", "state of another build");
            new (&s) Program();
            std::memcpy(&s.p, b.c_str(), sizeof s.p);
        });
}

Trajectory build(const Model &model, const Program &prog, double check_dt, bool skip_waits, double limit_scale)
{
    Trajectory r;
    r.model = model;
    irb140_trajectory_options opt{};
    opt.check_dt = check_dt;
    opt.skip_waits = skip_waits;
    opt.limit_scale = limit_scale;
    irb140_trajectory_violation viol{};
    irb140_error err{};
    if (int rc = irb140_trajectory_build(&model.m, &prog.p, &opt, &r.t, &viol, &err))
        fail_detail(rc, "irb140.Trajectory", err);
    if (r.t.pending > 0) {  // `speed: max` moves: time them, or refuse the program
        const int grid = 400;
        r.timing = std::make_shared<std::vector<double>>(irb140_timing_workspace_doubles(grid, r.t.pending));
        irb140_timing_workspace ws;
        irb140_data_init(&r.data.d);
        int rc = irb140_timing_workspace_init(&ws, r.timing->data(), r.timing->size(), grid, r.t.pending);
        if (!rc) rc = irb140_timing_apply(&model.m, &r.data.d, &r.t, nullptr, &ws, &viol, &err);
        if (rc) fail_detail(rc, "irb140.Trajectory", err);
    }
    return r;
}

nb::list segments(const Trajectory &s)
{
    nb::list out;
    for (int i = 0; i < s.t.count; ++i) {
        const irb140_segment &g = s.t.seg[i];
        nb::dict d;
        d["name"] = std::string(g.name);
        d["type"] = move_type_name(g.type);
        d["move"] = g.move;
        d["line"] = g.line;
        d["t0"] = g.t0;
        d["T"] = g.T;
        d["length"] = g.length;
        out.append(d);
    }
    return out;
}

/** Fields of a trajectory point and their widths, in the order of the returned dict. */
struct Field {
    const char *name;
    int width;
    size_t offset;
};

#define F(f, w) {#f, w, offsetof(irb140_trajectory_point, f)}
const Field FIELDS[] = {F(s, 3), F(pose, 7), F(pose_d, 7), F(pose_dd, 7), F(twist, 6), F(accel, 6),
                        F(q, -1), F(qd, -1), F(qdd, -1)};
#undef F

nb::dict sample(Trajectory &s, nb::handle t)
{
    const char *fn = "irb140.Trajectory.sample";
    InArray ts = in_array(t, fn, "t");
    if (ts.ndim > 1) fail(IRB140_E_INVAL, fn, "t has shape " + shape_str(ts.shape, ts.ndim) + ", expected () or (N,)");
    const npy_intp n = ts.size();
    const bool scalar = ts.ndim == 0;
    const int dof = s.t.dof;
    nb::dict out;
    double *buf[9];
    double *tt;
    npy_intp n1 = n;
    out["t"] = scalar ? nb::object(nb::float_(ts.data[0])) : new_array(1, &n1, &tt);
    void *segp;
    nb::object seg = new_typed(scalar ? 0 : 1, &n1, NPY_INT32, &segp);
    out["segment"] = seg;
    for (int k = 0; k < 9; ++k) {
        npy_intp shape[2] = {n, FIELDS[k].width < 0 ? dof : FIELDS[k].width};
        out[FIELDS[k].name] = scalar ? new_array(1, shape + 1, &buf[k]) : new_array(2, shape, &buf[k]);
    }
    irb140_trajectory_cursor cur;
    irb140_trajectory_cursor_reset(&cur);
    int rc = 0;
    npy_intp bad = 0;
    {
        std::optional<nb::gil_scoped_release> nogil;
        if (n >= GIL_FREE_BATCH) nogil.emplace();
        for (npy_intp i = 0; i < n && rc == 0; ++i) {
            irb140_trajectory_point pt;
            rc = irb140_trajectory_sample(&s.t, &s.model.m, &s.data.d, ts.data[i], &cur, &pt);
            bad = i;
            if (rc) break;
            if (!scalar) tt[i] = pt.t;
            ((int32_t *)segp)[i] = pt.segment;
            for (int k = 0; k < 9; ++k) {
                const int w = FIELDS[k].width < 0 ? dof : FIELDS[k].width;
                std::memcpy(buf[k] + i * w, (const char *)&pt + FIELDS[k].offset, sizeof(double) * (size_t)w);
            }
        }
    }
    if (rc) fail(rc, fn, "t = " + std::to_string(ts.data[bad]) + " s");
    if (scalar) out["segment"] = nb::int_(((int32_t *)segp)[0]);
    return out;
}

}  // namespace

void bind_trajectory(nb::module_ &m)
{
    bind_program(m);
    nb::class_<Trajectory>(m, "Trajectory",
                           "A program built into timed segments and checked against a model's limits; sampled at "
                           "any time with analytic derivatives (trajectory.h).")
        .def("__init__", [](Trajectory *self, const Model &model, const Program &prog, double check_dt,
                            bool skip_waits, double limit_scale) {
            new (self) Trajectory(build(model, prog, check_dt, skip_waits, limit_scale));
        }, nb::arg("model"), nb::arg("program"), nb::arg("check_dt") = 0.0, nb::arg("skip_waits") = false,
           nb::arg("limit_scale") = 0.0,
           "Build and check: check_dt [s] (0: 1 ms), skip_waits drops WaitTime moves, limit_scale scales qd_max and "
           "qdd_max (0: 1). Raises JointLimitError, UnreachableError, SingularError, RangeError or "
           "InvalidArgumentError naming the move, time, joint and limit.")
        .def_prop_ro("duration", [](const Trajectory &s) { return s.t.duration; }, "s")
        .def_prop_ro("dof", [](const Trajectory &s) { return s.t.dof; })
        .def_prop_ro("model", [](const Trajectory &s) { return s.model; }, "The model it was built and checked with.")
        .def_prop_ro("segments", &segments, "The segments: name, type, move, line, t0 [s], T [s], length [m].")
        .def("__len__", [](const Trajectory &s) { return s.t.count; })
        .def("sample", &sample, nb::arg("t"),
             nb::sig("def sample(self, t: float | numpy.typing.ArrayLike) -> dict[str, typing.Any]"),
             "The reference at time t [s] (a number, or an array of N times, sampled in order with branch and "
             "quaternion-sign continuity): t, segment, s (s, ṡ, s̈), pose [x y z a b c d] and its derivatives "
             "pose_d, pose_dd, twist [v; ω], accel, q [rad], qd [rad/s], qdd [rad/s²].")
        .def("__getstate__", [](const Trajectory &s) {
            // the time-optimal tables travel too, with the base address their pointers refer to
            const double *base = s.timing ? s.timing->data() : nullptr;
            const size_t n = s.timing ? s.timing->size() * sizeof(double) : 0;
            return nb::make_tuple(nb::bytes((const char *)&s.t, sizeof s.t), nb::bytes((const char *)&s.model.m, sizeof s.model.m),
                                  nb::bytes((const char *)base, n), (uint64_t)(uintptr_t)base);
        })
        .def("__setstate__", [](Trajectory &s, nb::tuple st) {
            nb::bytes t = nb::cast<nb::bytes>(st[0]), mm = nb::cast<nb::bytes>(st[1]);
            if (t.size() != sizeof s.t || mm.size() != sizeof s.model.m)
                fail(IRB140_E_INVAL, "irb140.Trajectory.__setstate__", "state of another build");
            new (&s) Trajectory();
            std::memcpy(&s.t, t.c_str(), sizeof s.t);
            std::memcpy(&s.model.m, mm.c_str(), sizeof s.model.m);
            irb140_data_init(&s.data.d);
            if (st.size() < 4) return;
            nb::bytes tb = nb::cast<nb::bytes>(st[2]);
            if (tb.size() == 0) return;
            s.timing = std::make_shared<std::vector<double>>(tb.size() / sizeof(double));
            std::memcpy(s.timing->data(), tb.c_str(), tb.size());
            const uintptr_t old = (uintptr_t)nb::cast<uint64_t>(st[3]);
            const auto moved = [&](const double *p) { return s.timing->data() + ((uintptr_t)p - old) / sizeof(double); };
            for (int k = 0; k < s.t.count; ++k) {
                irb140_time_scaling &ts = s.t.seg[k].ts;
                if (ts.table_n <= 0) continue;
                ts.table_sd = moved(ts.table_sd);
                ts.table_t = moved(ts.table_t);
            }
        });
}

}  // namespace irb140py
