/* commands.h - the subcommands of `tow`, one file each (cli/cmd_NAME.c).
 * Each takes the arguments after its name (argv[0] is the subcommand name)
 * and returns the process exit status. */
#ifndef TOW_COMMANDS_H
#define TOW_COMMANDS_H

/* The whole program: argv[1] names the subcommand (cli/tow.c). */
int tow_main(int argc, char **argv);

int cmd_simulate(int argc, char **argv);    /* cli/cmd_simulate.c */
int cmd_check(int argc, char **argv);       /* cli/cmd_check.c */
int cmd_submit(int argc, char **argv);      /* cli/cmd_submit.c */
int cmd_tournament(int argc, char **argv);  /* cli/cmd_tournament.c */
int cmd_league(int argc, char **argv);      /* cli/cmd_tournament.c */
int cmd_isometric(int argc, char **argv);   /* cli/cmd_experiment.c */
int cmd_isokinetic(int argc, char **argv);  /* cli/cmd_experiment.c */
int cmd_sweep(int argc, char **argv);       /* cli/cmd_experiment.c */
int cmd_plot(int argc, char **argv);        /* cli/cmd_plot.c */
int cmd_view(int argc, char **argv);        /* cli/cmd_view.c */
int cmd_design(int argc, char **argv);      /* cli/cmd_design.c */
int cmd_metagame(int argc, char **argv);    /* cli/cmd_metagame.c */
int cmd_serve(int argc, char **argv);       /* cli/cmd_serve.c */
int cmd_roster(int argc, char **argv);      /* cli/cmd_roster.c */
int cmd_report(int argc, char **argv);      /* cli/cmd_report.c */
int cmd_edit(int argc, char **argv);        /* cli/cmd_edit.c */
int cmd_export_osim(int argc, char **argv); /* cli/cmd_export_osim.c */

#endif
