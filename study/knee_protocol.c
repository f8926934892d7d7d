/* SPDX-License-Identifier: BSD-3-Clause */
/* knee_protocol.c - the knee's simulated measurement protocol (knee_protocol.h). */
#include "knee_protocol.h"

unsigned kp_simulate_rows(pst_knee_observation *obs)
{
    unsigned n = 0;
    int g, f, k;
    for (g = 0; g < 3; g++) /* VV intact; AP intact; AP resected */
        for (f = 0; f < (g == 0 ? 4 : (g == 1 ? 3 : 1)); f++)
            for (k = -5; k <= 5; k++) {
                obs[n].protocol = g == 0 ? PST_KNEE_PROTOCOL_VV : PST_KNEE_PROTOCOL_AP;
                obs[n].pcl_resected = g == 2;
                obs[n].flexion_deg = (pst_real)(30 * f);
                obs[n].load = (pst_real)(g == 0 ? k : 10 * k);
                obs[n].response = PST_R(0.0);
                n++;
            }
    return n;
}
