/* osim.c - the tug of war as an OpenSim 4 model (tow_sim.h; docs/osim.md).
 *
 * Written from OpenSim's documented XML (OpenSimDocument Version 40000):
 * a Model with its Ground, a BodySet with the block, a JointSet with the
 * SliderJoint that moves it along the ground's X axis (its Coordinate is
 * named `x`, the .mot files' column, so `tow simulate --out` output
 * animates the block), and a ForceSet with the two muscles as
 * Schutte1993Muscle_Deprecated, OpenSim's class for SIMM's muscle. Muscle
 * names are the .mot files' column prefixes. The geometry is the engine's:
 * supports' inner faces at -0.35 and +0.35 m, the block 0.1 m wide, each
 * muscle from its support to the near face of the block (0.3 m at x = 0).
 * What OpenSim's class cannot say (model 7's tau_act and tau_deact) is
 * written as a comment beside it. */
#include "tow_sim.h"
#include "tow_util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SUPPORT_FACE_M 0.35     /* the supports' inner faces, +-m (SPEC 1: 0.7 m apart) */
#define BLOCK_HALF_M 0.05       /* half the block's width, m (its faces meet the supports at
                                   x = +-TOW_SUPPORT_GAP_M) */

static void num(tow_strbuf *b, double v)
{
    char t[40];
    tow_strbuf_puts(b, tow_format_exact(t, sizeof t, v));
}

static void escaped(tow_strbuf *b, const char *s)
{
    tow_html_escape(b, s);      /* & < > " ' : the same five for XML */
}

static void spline(tow_strbuf *b, const char *tag, const tow_function *f, const char *why)
{
    tow_strbuf_printf(b, "\t\t\t\t\t<%s>\n", tag);
    if (why)
        tow_strbuf_printf(b, "\t\t\t\t\t\t<!--%s-->\n", why);
    tow_strbuf_printf(b, "\t\t\t\t\t\t<SimmSpline name=\"%s\">\n\t\t\t\t\t\t\t<x>", tag);
    for (int i = 0; i < f->n; i++) {
        if (i)
            tow_strbuf_puts(b, " ");
        num(b, f->x[i]);
    }
    tow_strbuf_puts(b, "</x>\n\t\t\t\t\t\t\t<y>");
    for (int i = 0; i < f->n; i++) {
        if (i)
            tow_strbuf_puts(b, " ");
        num(b, f->y[i]);
    }
    tow_strbuf_printf(b, "</y>\n\t\t\t\t\t\t</SimmSpline>\n\t\t\t\t\t</%s>\n", tag);
}

static void muscle(tow_strbuf *b, const tow_muscle *m, const char *name, int side)
{
    double sign = side ? 1.0 : -1.0;
    double ground_x = sign * SUPPORT_FACE_M;                        /* +-0.35 m */
    double block_x = sign * BLOCK_HALF_M;                           /* +-0.05 m */
    tow_strbuf_puts(b, "\t\t\t\t<Schutte1993Muscle_Deprecated name=\"");
    escaped(b, name);
    tow_strbuf_printf(b, "\">\n\t\t\t\t\t<!--muscle %d (%s)-->\n", side + 1,
                      side ? "right" : "left");
    if (m->model_number == 7) {
        char a[40], d[40];
        tow_strbuf_printf(b, "\t\t\t\t\t<!--SIMM model 7 activation: tau_act %s s, tau_deact "
                          "%s s (OpenSim's class has model 4's activation1 and activation2 "
                          "instead)-->\n", tow_format_exact(a, sizeof a, m->tau_act_s),
                          tow_format_exact(d, sizeof d, m->tau_deact_s));
    }
    tow_strbuf_puts(b, "\t\t\t\t\t<GeometryPath name=\"geometrypath\">\n"
                       "\t\t\t\t\t\t<PathPointSet>\n\t\t\t\t\t\t\t<objects>\n");
    for (int p = 0; p < 2; p++) {
        tow_strbuf_puts(b, "\t\t\t\t\t\t\t\t<PathPoint name=\"");
        escaped(b, name);
        tow_strbuf_printf(b, "-P%d\">\n\t\t\t\t\t\t\t\t\t<socket_parent_frame>%s"
                          "</socket_parent_frame>\n\t\t\t\t\t\t\t\t\t<location>", p + 1,
                          p ? "/bodyset/block" : "/ground");
        num(b, p ? block_x : ground_x);
        tow_strbuf_puts(b, " 0 0</location>\n\t\t\t\t\t\t\t\t</PathPoint>\n");
    }
    tow_strbuf_puts(b, "\t\t\t\t\t\t\t</objects>\n\t\t\t\t\t\t\t<groups />\n"
                       "\t\t\t\t\t\t</PathPointSet>\n\t\t\t\t\t</GeometryPath>\n");
    const struct { const char *tag; double v; } props[] = {
        {"max_isometric_force", m->max_force_N},
        {"optimal_fiber_length", m->optimal_fiber_length_m},
        {"tendon_slack_length", m->tendon_slack_length_m},
        {"pennation_angle_at_optimal", m->pennation_angle_rad},
        {"max_contraction_velocity", 1.0 / m->timescale_s},
        {"time_scale", m->timescale_s},
        {"activation1", m->activation1},
        {"activation2", m->activation2},
        {"damping", m->damping_norm},
    };
    for (size_t i = 0; i < sizeof props / sizeof props[0]; i++) {
        tow_strbuf_printf(b, "\t\t\t\t\t<%s>", props[i].tag);
        num(b, props[i].v);
        tow_strbuf_printf(b, "</%s>\n", props[i].tag);
    }
    spline(b, "tendon_force_length_curve", &m->tendon_curve, NULL);
    spline(b, "active_force_length_curve", &m->active_curve, NULL);
    if (m->passive_kind == TOW_PASSIVE_CURVE) {
        spline(b, "passive_force_length_curve", &m->passive_curve,
               "the file's curve; the tournament switches passive force off");
    } else {
        double x[3] = {0.5, 1.0, 1.5}, y[3] = {0, 0, 0};
        tow_function zero = {.n = 3, .x = x, .y = y};
        spline(b, "passive_force_length_curve", &zero,
               "no passive force: the tournament switches it off");
    }
    tow_strbuf_puts(b, "\t\t\t\t</Schutte1993Muscle_Deprecated>\n");
}

static void brick(tow_strbuf *b, const char *indent, const char *name, double hx, double hy,
                  double hz)
{
    tow_strbuf_printf(b, "%s<attached_geometry>\n%s\t<Brick name=\"%s\">\n"
                      "%s\t\t<socket_frame>..</socket_frame>\n%s\t\t<half_lengths>",
                      indent, indent, name, indent, indent);
    num(b, hx);
    tow_strbuf_puts(b, " ");
    num(b, hy);
    tow_strbuf_puts(b, " ");
    num(b, hz);
    tow_strbuf_printf(b, "</half_lengths>\n%s\t</Brick>\n%s</attached_geometry>\n", indent,
                      indent);
}

char *tow_osim_text(const tow_muscle *left, const tow_muscle *right)
{
    char p1[TOW_NAME_MAX + 8] = "", p2[TOW_NAME_MAX + 8] = "";
    tow_mot_column_prefixes(left ? left->name : NULL, right ? right->name : NULL, p1, p2);
    tow_strbuf b = {0};
    tow_strbuf_puts(&b, "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n"
                        "<!-- Written by tow export-osim: the virtual muscle tug of war. The "
                        "coordinate x and the muscle names are the columns of the .mot files "
                        "tow writes (docs/osim.md). -->\n"
                        "<OpenSimDocument Version=\"40000\">\n\t<Model name=\"tug_of_war\">\n"
                        "\t\t<length_units>meters</length_units>\n"
                        "\t\t<force_units>N</force_units>\n"
                        "\t\t<gravity>0 -9.8066499999999994 0</gravity>\n"
                        "\t\t<Ground name=\"ground\">\n\t\t\t<components>\n");
    for (int s = 0; s < 2; s++) {
        double sign = s ? 1.0 : -1.0;
        tow_strbuf_printf(&b, "\t\t\t\t<PhysicalOffsetFrame name=\"support_%s\">\n",
                          s ? "right" : "left");
        brick(&b, "\t\t\t\t\t", s ? "support_right_geometry" : "support_left_geometry", 0.01,
              0.05, 0.05);
        tow_strbuf_puts(&b, "\t\t\t\t\t<socket_parent>/ground</socket_parent>\n"
                            "\t\t\t\t\t<translation>");
        num(&b, sign * (SUPPORT_FACE_M + 0.01));    /* a 2 cm support, inner face at +-0.35 */
        tow_strbuf_puts(&b, " 0 0</translation>\n\t\t\t\t\t<orientation>0 0 0</orientation>\n"
                            "\t\t\t\t</PhysicalOffsetFrame>\n");
    }
    tow_strbuf_puts(&b, "\t\t\t</components>\n\t\t</Ground>\n"
                        "\t\t<BodySet name=\"bodyset\">\n\t\t\t<objects>\n"
                        "\t\t\t\t<Body name=\"block\">\n");
    brick(&b, "\t\t\t\t\t", "block_geometry", BLOCK_HALF_M, BLOCK_HALF_M, BLOCK_HALF_M);
    /* A solid cube of side 2h: I = m (2h)^2 / 6 about each axis. */
    double inertia = TOW_BLOCK_MASS_KG * (2 * BLOCK_HALF_M) * (2 * BLOCK_HALF_M) / 6.0;
    tow_strbuf_puts(&b, "\t\t\t\t\t<mass>");
    num(&b, TOW_BLOCK_MASS_KG);
    tow_strbuf_puts(&b, "</mass>\n\t\t\t\t\t<mass_center>0 0 0</mass_center>\n"
                        "\t\t\t\t\t<inertia>");
    num(&b, inertia);
    tow_strbuf_puts(&b, " ");
    num(&b, inertia);
    tow_strbuf_puts(&b, " ");
    num(&b, inertia);
    tow_strbuf_puts(&b, " 0 0 0</inertia>\n\t\t\t\t</Body>\n\t\t\t</objects>\n"
                        "\t\t\t<groups />\n\t\t</BodySet>\n"
                        "\t\t<JointSet name=\"jointset\">\n\t\t\t<objects>\n"
                        "\t\t\t\t<SliderJoint name=\"block_slider\">\n"
                        "\t\t\t\t\t<socket_parent_frame>ground_offset</socket_parent_frame>\n"
                        "\t\t\t\t\t<socket_child_frame>block_offset</socket_child_frame>\n"
                        "\t\t\t\t\t<coordinates>\n\t\t\t\t\t\t<Coordinate name=\"x\">\n"
                        "\t\t\t\t\t\t\t<!--block position, m (+ = right): the .mot column x-->\n"
                        "\t\t\t\t\t\t\t<default_value>0</default_value>\n"
                        "\t\t\t\t\t\t\t<default_speed_value>0</default_speed_value>\n"
                        "\t\t\t\t\t\t\t<range>");
    num(&b, -TOW_SUPPORT_GAP_M);
    tow_strbuf_puts(&b, " ");
    num(&b, TOW_SUPPORT_GAP_M);
    tow_strbuf_puts(&b, "</range>\n\t\t\t\t\t\t\t<clamped>true</clamped>\n"
                        "\t\t\t\t\t\t\t<locked>false</locked>\n"
                        "\t\t\t\t\t\t</Coordinate>\n\t\t\t\t\t</coordinates>\n"
                        "\t\t\t\t\t<frames>\n"
                        "\t\t\t\t\t\t<PhysicalOffsetFrame name=\"ground_offset\">\n"
                        "\t\t\t\t\t\t\t<socket_parent>/ground</socket_parent>\n"
                        "\t\t\t\t\t\t\t<translation>0 0 0</translation>\n"
                        "\t\t\t\t\t\t\t<orientation>0 0 0</orientation>\n"
                        "\t\t\t\t\t\t</PhysicalOffsetFrame>\n"
                        "\t\t\t\t\t\t<PhysicalOffsetFrame name=\"block_offset\">\n"
                        "\t\t\t\t\t\t\t<socket_parent>/bodyset/block</socket_parent>\n"
                        "\t\t\t\t\t\t\t<translation>0 0 0</translation>\n"
                        "\t\t\t\t\t\t\t<orientation>0 0 0</orientation>\n"
                        "\t\t\t\t\t\t</PhysicalOffsetFrame>\n"
                        "\t\t\t\t\t</frames>\n\t\t\t\t</SliderJoint>\n\t\t\t</objects>\n"
                        "\t\t\t<groups />\n\t\t</JointSet>\n"
                        "\t\t<ForceSet name=\"forceset\">\n\t\t\t<objects>\n");
    if (left)
        muscle(&b, left, p1, 0);
    if (right)
        muscle(&b, right, p2, 1);
    tow_strbuf_puts(&b, "\t\t\t</objects>\n\t\t\t<groups />\n\t\t</ForceSet>\n"
                        "\t</Model>\n</OpenSimDocument>\n");
    return tow_strbuf_finish(&b);
}
