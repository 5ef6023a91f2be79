// One library call per state: a state is (q) or (q, qd[, qdd | tau]) of shape (dof,), or N of
// them stacked as (N, dof); the output is (item...) or (N, item...). Batches run without the GIL.
// Where the library has a batched form (irb140_*_batch: 4 states per SIMD block), N states go
// to it in one call instead (`batch`); its results are the single form's, bit for bit.
#pragma once
#include "common.hpp"
#include <cmath>
#include <cstddef>
#include <optional>
#include <type_traits>
#include <algorithm>

namespace irb140py {

/** On IRB140_E_NONFINITE: the first NaN/Inf of the inputs, for the message ("qd[2] = nan"). */
std::string first_nonfinite(const InArray *in, const char *const *names, int count, npy_intp state, npy_intp dof);

/** States per batched call (a multiple of the 4 lanes); the Python batch goes in chunks of it. */
constexpr npy_intp BATCH_CHUNK = 256;

/** The batched forms' workspace of this thread (12 KB, irb140/model/batch.h). */
inline irb140_batch_data *batch_work()
{
    static thread_local irb140_batch_data work;  // zeroed: path IRB140_BATCH_AUTO
    return &work;
}

/**
 * call(p, o) computes one state (p[k]: input k, o: its output); batch(n, p, o, status), when not
 * nullptr, computes n states stored one after the other and fills status[0..n).
 */
template <int NIN, class Call, class Batch = std::nullptr_t>
nb::object map_states(const char *fn, const Model &model, const nb::handle (&args)[NIN],
                      const char *const (&names)[NIN], const npy_intp *item, int item_nd, nb::handle out,
                      Call &&call, Batch &&batch = nullptr)
{
    const npy_intp dof = model.m.dof;
    InArray in[NIN];
    npy_intp n = -1;
    for (int k = 0; k < NIN; ++k) {
        in[k] = in_array(args[k], fn, names[k]);
        const npy_intp nk = batch_of(in[k], &dof, 1, fn, names[k]);
        if (k == 0) n = nk;
        else if (nk != n)
            fail(IRB140_E_INVAL, fn, std::string(names[k]) + " has shape " + shape_str(in[k].shape, in[k].ndim) +
                                         ", " + names[0] + " " + shape_str(in[0].shape, in[0].ndim) +
                                         ": one state each, or N each");
    }
    npy_intp per = 1;
    for (int i = 0; i < item_nd; ++i) per *= item[i];
    double *o;
    nb::object r = out_array(out, n, item, item_nd, fn, &o);
    const double *p[NIN];
    int rc = 0;
    npy_intp bad = 0;
    if (n < 0) {
        for (int k = 0; k < NIN; ++k) p[k] = in[k].data;
        rc = call(p, o);
    } else {
        std::optional<nb::gil_scoped_release> nogil;
        if (n >= GIL_FREE_BATCH) nogil.emplace();
        if constexpr (!std::is_same_v<std::decay_t<Batch>, std::nullptr_t>) {
            // chunks of BATCH_CHUNK states, the status on the stack: nothing allocated
            int status[BATCH_CHUNK];
            for (npy_intp first = 0; first < n && rc == 0; first += BATCH_CHUNK) {
                const npy_intp count = std::min<npy_intp>(BATCH_CHUNK, n - first);
                for (int k = 0; k < NIN; ++k) p[k] = in[k].data + first * dof;
                if (batch((size_t)count, p, o + first * per, status) != 0)
                    for (npy_intp i = 0; i < count && rc == 0; ++i) rc = status[i], bad = first + i;
            }
        } else {
            for (npy_intp i = 0; i < n && rc == 0; ++i) {
                for (int k = 0; k < NIN; ++k) p[k] = in[k].data + i * dof;
                rc = call(p, o + i * per);
                bad = i;
            }
        }
    }
    if (rc) {
        std::string what = n < 0 ? "" : "state " + std::to_string((long long)bad);
        if (rc == IRB140_E_NONFINITE) {
            std::string which = first_nonfinite(in, names, NIN, n < 0 ? 0 : bad, dof);
            what = what.empty() ? which : what + ": " + which;
        }
        fail(rc, fn, what);
    }
    return r;
}

}  // namespace irb140py
