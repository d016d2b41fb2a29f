/* msd_ops_plugin.cc - gcc plugin that counts the floating-point operations of the code it
 * compiles (the operation-counting build of bench/ and tests/, never the library itself).
 *
 * Before every floating-point addition or subtraction, multiplication, division and negation
 * (a GIMPLE assignment whose result is a scalar floating type), every floating-point comparison,
 * and every call to sqrt or to another libm function (sin, cos, atan2, exp, ...), it inserts the
 * increment of a thread-local counter: msd_count_add, msd_count_mul, msd_count_div,
 * msd_count_neg, msd_count_cmp, msd_count_sqrt, msd_count_libm (extern unsigned long long,
 * defined by the counting program: bench/ops/msd_count.c). Arithmetic on complex or vector
 * floating types, which it would not count, is a compile error.
 *
 * The pass runs right after the control-flow graph is built, before any optimisation and
 * before inlining: it counts the operations of the source as written, each time it is
 * executed, whatever the source style (operators, compound assignments, helpers, macros), and
 * the count does not depend on the optimisation level. The counters are memory side effects
 * only: the floating-point operations themselves are untouched, so the counted build computes
 * the same bits as the plain build (ctest ops_count_build_computes_same_bits).
 *
 * Options: -fplugin-arg-msd_ops_plugin-verbose prints a note at every counted operation.
 * Build: g++ -shared -fPIC -fno-rtti -I$(gcc -print-file-name=plugin)/include (bench/ops/). */
#include "gcc-plugin.h"
#include "plugin-version.h"

#include "tree.h"
#include "tree-pass.h"
#include "context.h"
#include "function.h"
#include "basic-block.h"
#include "gimple.h"
#include "gimple-iterator.h"
#include "gimple-expr.h"
#include "stringpool.h"
#include "varasm.h"
#include "diagnostic-core.h"
#include "gtype-desc.h"

#include <cstring>

int plugin_is_GPL_compatible;

namespace {

enum counter { C_ADD, C_MUL, C_DIV, C_NEG, C_CMP, C_SQRT, C_LIBM, C_COUNT };
const char *const counter_names[C_COUNT] = {
    "msd_count_add", "msd_count_mul", "msd_count_div", "msd_count_neg",
    "msd_count_cmp", "msd_count_sqrt", "msd_count_libm"};

/* The counters' declarations, made once per translation unit (a garbage-collection root). */
tree counter_decls[C_COUNT];
const struct ggc_root_tab counter_roots[] = {
    {&counter_decls[0], C_COUNT, sizeof(counter_decls[0]), &gt_ggc_mx_tree_node,
     &gt_pch_nx_tree_node},
    LAST_GGC_ROOT_TAB};

bool verbose = false;

tree counter_decl(int k)
{
    if (counter_decls[k] == NULL_TREE) {
        tree d = build_decl(UNKNOWN_LOCATION, VAR_DECL, get_identifier(counter_names[k]),
                            long_long_unsigned_type_node);
        TREE_PUBLIC(d) = 1;
        DECL_EXTERNAL(d) = 1;
        TREE_USED(d) = 1;
        set_decl_tls_model(d, decl_default_tls_model(d));
        counter_decls[k] = d;
    }
    return counter_decls[k];
}

/* counter = counter + 1, before the statement at gsi. */
void insert_increment(gimple_stmt_iterator *gsi, int k, location_t loc)
{
    tree var = counter_decl(k);
    tree tmp = create_tmp_reg(long_long_unsigned_type_node, "msd_count");
    gassign *load = gimple_build_assign(tmp, var);
    gassign *add = gimple_build_assign(tmp, PLUS_EXPR, tmp,
                                       build_int_cst(long_long_unsigned_type_node, 1));
    gassign *store = gimple_build_assign(var, tmp);
    gimple_set_location(load, loc);
    gimple_set_location(add, loc);
    gimple_set_location(store, loc);
    gsi_insert_before(gsi, load, GSI_SAME_STMT);
    gsi_insert_before(gsi, add, GSI_SAME_STMT);
    gsi_insert_before(gsi, store, GSI_SAME_STMT);
    if (verbose) {
        inform(loc, "%<msd_ops%>: %s", counter_names[k] + strlen("msd_count_"));
    }
}

bool is_float(tree t) { return t != NULL_TREE && FLOAT_TYPE_P(TREE_TYPE(t)); }

/* The counter of an assignment, or -1. */
int assign_counter(gimple *stmt)
{
    tree lhs = gimple_assign_lhs(stmt);
    const enum tree_code code = gimple_assign_rhs_code(stmt);
    if (TREE_CODE_CLASS(code) == tcc_comparison) {
        return is_float(gimple_assign_rhs1(stmt)) ? C_CMP : -1;
    }
    if (!is_float(lhs)) {
        return -1;
    }
    int k = -1;
    switch (code) {
    case PLUS_EXPR:
    case MINUS_EXPR:
        k = C_ADD;
        break;
    case MULT_EXPR:
        k = C_MUL;
        break;
    case RDIV_EXPR:
        k = C_DIV;
        break;
    case NEGATE_EXPR:
        k = C_NEG;
        break;
    default:
        return -1;
    }
    if (!SCALAR_FLOAT_TYPE_P(TREE_TYPE(lhs))) {
        error_at(gimple_location(stmt),
                 "%<msd_ops%>: arithmetic on a complex or vector floating type is not counted");
    }
    return k;
}

/* The counter of a call: sqrt, or another libm function; -1 for anything else. */
int call_counter(gimple *stmt)
{
    if (!gimple_call_builtin_p(stmt, BUILT_IN_NORMAL)) {
        return -1;
    }
    switch (DECL_FUNCTION_CODE(gimple_call_fndecl(stmt))) {
    CASE_FLT_FN(BUILT_IN_SQRT):
        return C_SQRT;
    CASE_FLT_FN(BUILT_IN_SIN):
    CASE_FLT_FN(BUILT_IN_COS):
    CASE_FLT_FN(BUILT_IN_SINCOS):
    CASE_FLT_FN(BUILT_IN_TAN):
    CASE_FLT_FN(BUILT_IN_ASIN):
    CASE_FLT_FN(BUILT_IN_ACOS):
    CASE_FLT_FN(BUILT_IN_ATAN):
    CASE_FLT_FN(BUILT_IN_ATAN2):
    CASE_FLT_FN(BUILT_IN_SINH):
    CASE_FLT_FN(BUILT_IN_COSH):
    CASE_FLT_FN(BUILT_IN_TANH):
    CASE_FLT_FN(BUILT_IN_EXP):
    CASE_FLT_FN(BUILT_IN_EXP2):
    CASE_FLT_FN(BUILT_IN_EXPM1):
    CASE_FLT_FN(BUILT_IN_LOG):
    CASE_FLT_FN(BUILT_IN_LOG2):
    CASE_FLT_FN(BUILT_IN_LOG10):
    CASE_FLT_FN(BUILT_IN_LOG1P):
    CASE_FLT_FN(BUILT_IN_POW):
    CASE_FLT_FN(BUILT_IN_HYPOT):
    CASE_FLT_FN(BUILT_IN_CBRT):
    CASE_FLT_FN(BUILT_IN_FMOD):
        return C_LIBM;
    default:
        return -1;
    }
}

const pass_data count_pass_data = {
    GIMPLE_PASS,    "msd_ops", OPTGROUP_NONE, TV_NONE, PROP_gimple_any | PROP_cfg, 0, 0, 0,
    0};

struct count_pass : gimple_opt_pass {
    explicit count_pass(gcc::context *ctx) : gimple_opt_pass(count_pass_data, ctx) {}
    opt_pass *clone() override { return this; }
    unsigned int execute(function *fun) override
    {
        if (in_system_header_at(DECL_SOURCE_LOCATION(fun->decl))) {
            return 0;
        }
        basic_block bb;
        FOR_EACH_BB_FN(bb, fun)
        {
            for (gimple_stmt_iterator gsi = gsi_start_bb(bb); !gsi_end_p(gsi); gsi_next(&gsi)) {
                gimple *stmt = gsi_stmt(gsi);
                int k = -1;
                if (is_gimple_assign(stmt)) {
                    k = assign_counter(stmt);
                } else if (gimple_code(stmt) == GIMPLE_COND) {
                    k = is_float(gimple_cond_lhs(stmt)) ? C_CMP : -1;
                } else if (is_gimple_call(stmt)) {
                    k = call_counter(stmt);
                }
                if (k >= 0) {
                    insert_increment(&gsi, k, gimple_location(stmt));
                }
            }
        }
        return 0;
    }
};

} // namespace

int plugin_init(struct plugin_name_args *info, struct plugin_gcc_version *version)
{
    if (!plugin_default_version_check(version, &gcc_version)) {
        error("%<msd_ops%>: plugin built for gcc %s, not this compiler", gcc_version.basever);
        return 1;
    }
    for (int i = 0; i < info->argc; ++i) {
        if (strcmp(info->argv[i].key, "verbose") == 0) {
            verbose = true;
        } else {
            error("%<msd_ops%>: unknown option %qs", info->argv[i].key);
            return 1;
        }
    }
    struct register_pass_info pass;
    pass.pass = new count_pass(g);
    pass.reference_pass_name = "cfg";
    pass.ref_pass_instance_number = 1;
    pass.pos_op = PASS_POS_INSERT_AFTER;
    register_callback(info->base_name, PLUGIN_PASS_MANAGER_SETUP, NULL, &pass);
    register_callback(info->base_name, PLUGIN_REGISTER_GGC_ROOTS, NULL,
                      const_cast<ggc_root_tab *>(counter_roots));
    static struct plugin_info about = {"1", "counts floating-point operations (msd bench/ops)"};
    register_callback(info->base_name, PLUGIN_INFO, NULL, &about);
    return 0;
}
