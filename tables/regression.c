#include "pst_tables.h"
const pst_regression_set pst_regression_table[PST_TRAINING_SETS] = {{0}};
const char pst_regression_source[] = "bootstrap";
