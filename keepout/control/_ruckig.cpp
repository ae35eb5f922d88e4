// ruckig for compiled callers: one C function that numba kernels call (see ruckig_bridge.py).
//
// It solves exactly what keepout.control.motion.MotionController asks of ruckig's Python
// binding -- a fresh trajectory (as after reset()), sampled one control cycle along -- with
// the same library, linked from the ruckig wheel's static archive. Python's cost per call
// into the binding is several times ruckig's own work, which is why this exists.
#include <Python.h>

#include <cstddef>

#include <ruckig/ruckig.hpp>

namespace {

// Inputs: DOFs each of current position, current velocity, target position, target
// velocity, maximum velocity, maximum acceleration; accelerations start and end at zero,
// jerk is unbounded (so every profile is a trapezoid). Writes the velocity one ``cycle``
// (s) along and returns ruckig's Result.
template <std::size_t DOFs>
int solve(double cycle, bool phase, const double* in, double* velocity) {
    ruckig::Ruckig<DOFs> otg {cycle};
    ruckig::InputParameter<DOFs> input;
    ruckig::OutputParameter<DOFs> output;
    if (phase) {
        input.synchronization = ruckig::Synchronization::Phase;
    }
    for (std::size_t i = 0; i < DOFs; ++i) {
        input.current_position[i] = in[i];
        input.current_velocity[i] = in[DOFs + i];
        input.target_position[i] = in[2 * DOFs + i];
        input.target_velocity[i] = in[3 * DOFs + i];
        input.max_velocity[i] = in[4 * DOFs + i];
        input.max_acceleration[i] = in[5 * DOFs + i];
        input.current_acceleration[i] = 0.0;
        input.target_acceleration[i] = 0.0;
    }
    const int result = otg.update(input, output);
    for (std::size_t i = 0; i < DOFs; ++i) {
        velocity[i] = output.new_velocity[i];
    }
    return result;
}

}  // namespace

// Result codes beyond ruckig's own (which are 1, 0 and negative numbers above -200); the
// numba side adds -202 (ruckig_bridge.SHORT_INPUT).
constexpr int BAD_DOFS = -200;
constexpr int EXCEPTION = -201;

// The one symbol this library exports (it is built with hidden visibility, so that its copy
// of ruckig never stands in for the Python binding's).
#if defined(_WIN32)
#define KEEPOUT_EXPORT __declspec(dllexport)
#else
#define KEEPOUT_EXPORT __attribute__((visibility("default")))
#endif

extern "C" KEEPOUT_EXPORT int keepout_ruckig_trapezoid(long dofs, double cycle, long phase,
                                                       const double* in, double* velocity) {
    try {
        if (dofs == 1) {
            return solve<1>(cycle, phase != 0, in, velocity);
        }
        if (dofs == 2) {
            return solve<2>(cycle, phase != 0, in, velocity);
        }
        return BAD_DOFS;
    } catch (...) {
        return EXCEPTION;
    }
}

// A Python module only so that setuptools builds and installs the library like any other
// extension; Python code reaches the function through keepout.control.ruckig_bridge.
static PyModuleDef module = {PyModuleDef_HEAD_INIT, "_ruckig",
                             "ruckig's trapezoid for numba kernels (keepout_ruckig_trapezoid)",
                             -1, nullptr};

PyMODINIT_FUNC PyInit__ruckig(void) { return PyModule_Create(&module); }
