/*
 * A minimal FMI 2.0 co-simulation master in C for LdvmAero.fmu: proof that a non-Python host can
 * run the FMU, and the recipe for one (see interface/README.md, "Non-Python hosts").
 *
 *   cc -O2 -o ldvm_host interface/hosts/c/ldvm_host.c -ldl
 *   PYTHONPATH=<venv>/lib/python3.X/site-packages \
 *     ./ldvm_host <libpython3.X.so.1.0> <extracted FMU folder> <steps> <step size>
 *
 * What a C/C++ host needs (the FMU's binary is a pythonfmu shim that embeds CPython):
 *   1. libpython loaded with global symbol visibility BEFORE the FMU's binary: the binary leaves
 *      the Python C API unresolved, and the extension modules of numpy & co. need it too. This host
 *      dlopen()s it with RTLD_GLOBAL; linking the host with -lpython3.X or LD_PRELOAD work as well.
 *   2. the interpreter started by the host (Py_InitializeEx, then release the GIL) and finalised by
 *      the host (Py_FinalizeEx) after the last fmi2FreeInstance and before exit(); otherwise the
 *      FMU's binary finalises it from a library destructor during exit(), which crashes about one
 *      run in two once numba is loaded.
 *   3. the interpreter's standard library (found from libpython's install prefix; PYTHONHOME
 *      otherwise) and the environment with numpy, scipy and numba on PYTHONPATH (an embedded
 *      interpreter does not know about a venv).
 *   4. the FMU extracted to a folder whose path has no characters that need %-escaping in a file
 *      URI (pythonfmu strips "file://" and uses the rest as a path).
 *
 * The FMU's inputs are the body state at the END of each step; this host drives a harmonic pitch
 * alpha = 0.05 sin(t), about the default pivot, and prints time, Cl, Cm and n_tev after each step
 * as "%.17g" so that the Python side can compare to the last bit.
 */
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The FMI 2.0 types and calls this host uses (from the FMI 2.0 standard). */
typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef const char *fmi2String;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef struct {
    void (*logger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

typedef fmi2Component (*Instantiate)(fmi2String, fmi2Type, fmi2String, fmi2String,
                                     const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
typedef fmi2Status (*SetupExperiment)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real);
typedef fmi2Status (*Simple)(fmi2Component);
typedef fmi2Status (*SetReal)(fmi2Component, const fmi2ValueReference *, size_t, const fmi2Real *);
typedef fmi2Status (*GetReal)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *);
typedef fmi2Status (*GetInteger)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Integer *);
typedef fmi2Status (*DoStep)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
typedef void (*FreeInstance)(fmi2Component);

/* value references of LdvmAero (interface/VARIABLES.md); a real host reads modelDescription.xml */
enum { VR_ALPHA = 0, VR_ALPHA_DOT = 1, VR_CL = 6, VR_CM = 8, VR_N_TEV = 15 };

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    char text[4096];
    va_list args;
    va_start(args, message);
    vsnprintf(text, sizeof text, message, args); /* the message is a printf format (FMI 2.0) */
    va_end(args);
    fprintf(stderr, "[%s %d %s] %s\n", instance, (int)status, category ? category : "", text);
    (void)env;
}

static void *symbol(void *lib, const char *name) {
    void *f = dlsym(lib, name);
    if (!f) {
        fprintf(stderr, "missing %s: %s\n", name, dlerror());
        exit(2);
    }
    return f;
}

int main(int argc, char **argv) {
    if (argc != 5) {
        fprintf(stderr, "usage: %s LIBPYTHON FMU_DIR STEPS STEP_SIZE\n", argv[0]);
        return 2;
    }
    const char *fmu_dir = argv[2];
    int steps = atoi(argv[3]);
    double h = atof(argv[4]);

    void *py = dlopen(argv[1], RTLD_NOW | RTLD_GLOBAL); /* 1. libpython, global */
    if (!py) {
        fprintf(stderr, "cannot load %s: %s\n", argv[1], dlerror());
        return 2;
    }
    /* 2. start the interpreter here, and stop it before exit(): left to the FMU's binary, Python
     * would be finalised by a library destructor during exit(), after the destructors of
     * libraries loaded later (numba's LLVM among them) have run, and crash there. */
    void (*py_initialize)(int) = (void (*)(int))symbol(py, "Py_InitializeEx");
    int (*py_finalize)(void) = (int (*)(void))symbol(py, "Py_FinalizeEx");
    void *(*py_save_thread)(void) = (void *(*)(void))symbol(py, "PyEval_SaveThread");
    void (*py_restore_thread)(void *) = (void (*)(void *))symbol(py, "PyEval_RestoreThread");
    py_initialize(0);                     /* 0: leave the host's signal handlers alone */
    void *main_thread = py_save_thread(); /* release the GIL: the FMU takes it for each call */
    char path[4096], uri[4096];
    snprintf(path, sizeof path, "%s/binaries/linux64/LdvmAero.so", fmu_dir);
    void *lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "cannot load %s: %s\n", path, dlerror());
        return 2;
    }
    snprintf(uri, sizeof uri, "file://%s/resources", fmu_dir);

    Instantiate instantiate = (Instantiate)symbol(lib, "fmi2Instantiate");
    SetupExperiment setup = (SetupExperiment)symbol(lib, "fmi2SetupExperiment");
    Simple enter_init = (Simple)symbol(lib, "fmi2EnterInitializationMode");
    Simple exit_init = (Simple)symbol(lib, "fmi2ExitInitializationMode");
    Simple terminate = (Simple)symbol(lib, "fmi2Terminate");
    SetReal set_real = (SetReal)symbol(lib, "fmi2SetReal");
    GetReal get_real = (GetReal)symbol(lib, "fmi2GetReal");
    GetInteger get_integer = (GetInteger)symbol(lib, "fmi2GetInteger");
    DoStep do_step = (DoStep)symbol(lib, "fmi2DoStep");
    FreeInstance free_instance = (FreeInstance)symbol(lib, "fmi2FreeInstance");

    fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    fmi2Component c = instantiate("aero", fmi2CoSimulation, "", uri, &callbacks, 0, 1);
    if (!c) {
        fprintf(stderr, "fmi2Instantiate failed\n");
        return 1;
    }
    if (setup(c, 0, 0.0, 0.0, 0, 0.0) > fmi2Warning || enter_init(c) > fmi2Warning) return 1;
    const fmi2ValueReference in_vr[2] = {VR_ALPHA, VR_ALPHA_DOT};
    fmi2Real in[2] = {0.0, 0.05}; /* the state at t = 0 */
    set_real(c, in_vr, 2, in);
    if (exit_init(c) > fmi2Warning) return 1;

    const fmi2ValueReference out_vr[2] = {VR_CL, VR_CM};
    const fmi2ValueReference n_vr[1] = {VR_N_TEV};
    double t = 0.0;
    for (int k = 0; k < steps; k++) {
        double t1 = (k + 1) * h;
        in[0] = 0.05 * sin(t1); /* the state at the END of the step */
        in[1] = 0.05 * cos(t1);
        set_real(c, in_vr, 2, in);
        fmi2Status s = do_step(c, t, t1 - t, 1);
        if (s != fmi2OK) {
            fprintf(stderr, "doStep failed with status %d at t = %g\n", (int)s, t);
            return 1;
        }
        fmi2Real out[2];
        fmi2Integer n[1];
        get_real(c, out_vr, 2, out);
        get_integer(c, n_vr, 1, n);
        printf("%.17g %.17g %.17g %d\n", t1, out[0], out[1], n[0]);
        t = t1;
    }
    terminate(c);
    free_instance(c);
    fflush(stdout);
    py_restore_thread(main_thread);
    py_finalize();
    return 0;
}
