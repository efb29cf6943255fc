/* Times pairs of FMUs on the default closed loop of master.c (regulator -> plant,
 * Gauss-Seidel, 3200 macro steps of 10 ms, the same calls in the same order), the
 * pairs alternating over several rounds so that the machine's load falls on all alike.
 * Instantiation and initialization are outside the timed part. Prints per pair the
 * median ns per macro step (with the fastest and slowest round), its final pose, and
 * its ratio to the first pair, both as the ratio of the medians and as the median of the
 * rounds' ratios (a round's pairs run back to back: the machine's slower spells, which
 * a long round of a slow pair averages over and a short one may miss, weigh less). Fails
 * when a pair's calls returned more than fmi2Warning or it ends more than 1e-9 m from
 * the first pair's final position (it would not do the same work).
 *
 *     timing ROUNDS REG/ PLANT/ REG/ PLANT/ ...      (unpacked FMUs, Linux)
 *
 * A PythonFMU library needs libpython loaded first (LD_PRELOAD) and reads its script
 * from the resource location, which this master passes as a file: URI. */

#include <limits.h>
#include <math.h>
#include <time.h>

#include "fmu.h"

#define STEPS 3200
#define STEP 0.01
#define MAX_PAIRS 8
#define MAX_ROUNDS 101

static const Callbacks CALLBACKS = {logger, NULL, NULL, NULL, NULL};

typedef struct {
    Fmu reg, plant;
    char reg_uri[PATH_MAX + 32], plant_uri[PATH_MAX + 32];
    unsigned reg_pose[3], reg_command[2], plant_command[2], plant_pose[3];
    double ns[MAX_ROUNDS]; /* per macro step, one per round */
    double pose[3];
    Status worst; /* the highest status any call of the timed loops returned */
} Pair;

static void resource_uri(const char *dir, char *out, size_t capacity) {
    char absolute[PATH_MAX];
    if (!realpath(dir, absolute)) {
        fprintf(stderr, "no folder %s\n", dir);
        exit(2);
    }
    snprintf(out, capacity, "file://%s/resources", absolute);
}

static void open_pair(Pair *p, const char *reg_dir, const char *plant_dir) {
    p->reg = load(reg_dir);
    p->plant = load(plant_dir);
    resource_uri(reg_dir, p->reg_uri, sizeof p->reg_uri);
    resource_uri(plant_dir, p->plant_uri, sizeof p->plant_uri);
    const char *pose[3] = {"x", "y", "theta"}, *command[2] = {"v", "omega"};
    for (int i = 0; i < 3; i++) {
        p->reg_pose[i] = reference(&p->reg, pose[i]);
        p->plant_pose[i] = reference(&p->plant, pose[i]);
    }
    for (int i = 0; i < 2; i++) {
        p->reg_command[i] = reference(&p->reg, command[i]);
        p->plant_command[i] = reference(&p->plant, command[i]);
    }
}

static double now_ns(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e9 + (double)t.tv_nsec;
}

static Status worse(Status a, Status b) { return a > b ? a : b; }

/* One closed loop of the pair: set up, timed steps, final pose, freed. */
static void run(Pair *p, int round) {
    const Fmu *reg = &p->reg, *plant = &p->plant;
    Component r = reg->instantiate("regulator", 1, reg->guid, p->reg_uri, &CALLBACKS, 0, 0);
    Component q = plant->instantiate("plant", 1, plant->guid, p->plant_uri, &CALLBACKS, 0, 0);
    if (!r || !q) {
        fprintf(stderr, "cannot instantiate %s or %s\n", reg->guid, plant->guid);
        exit(2);
    }
    double pose[3], command[2];
    reg->setup(r, 0, 0.0, 0.0, 1, STEPS * STEP);
    plant->setup(q, 0, 0.0, 0.0, 1, STEPS * STEP);
    reg->enter(r);
    plant->enter(q);
    plant->get_real(q, p->plant_pose, 3, pose);
    reg->set_real(r, p->reg_pose, 3, pose);
    plant->exit_init(q);
    reg->exit_init(r);
    Status worst = 0;
    double start = now_ns();
    for (int k = 0; k < STEPS; k++) {
        double t = k * STEP;
        worst = worse(worst, plant->get_real(q, p->plant_pose, 3, pose));
        worst = worse(worst, reg->set_real(r, p->reg_pose, 3, pose));
        worst = worse(worst, reg->get_real(r, p->reg_command, 2, command));
        worst = worse(worst, plant->set_real(q, p->plant_command, 2, command));
        worst = worse(worst, reg->do_step(r, t, STEP, 1));
        worst = worse(worst, plant->do_step(q, t, STEP, 1));
    }
    p->ns[round] = (now_ns() - start) / STEPS;
    p->worst = worse(p->worst, worst);
    plant->get_real(q, p->plant_pose, 3, p->pose);
    reg->terminate(r);
    plant->terminate(q);
    reg->free_instance(r);
    plant->free_instance(q);
}

static int ascending(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The median of n sorted values. */
static double median_of(const double *sorted, int n) {
    return n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
}

int main(int argc, char **argv) {
    int rounds = argc > 1 ? atoi(argv[1]) : 0, pairs = (argc - 2) / 2;
    if (rounds < 1 || rounds > MAX_ROUNDS || pairs < 1 || pairs > MAX_PAIRS || argc % 2) {
        fprintf(stderr, "usage: timing ROUNDS (1 to %d) REG/ PLANT/ [REG/ PLANT/ ...] (up to %d pairs)\n", MAX_ROUNDS,
                MAX_PAIRS);
        return 2;
    }
    static Pair pair[MAX_PAIRS];
    for (int i = 0; i < pairs; i++) open_pair(&pair[i], argv[2 + 2 * i], argv[3 + 2 * i]);
    for (int round = 0; round < rounds; round++)
        for (int i = 0; i < pairs; i++) run(&pair[(round + i) % pairs], round); /* each pair leads in turn */
    double first = 0.0, ratios[MAX_PAIRS][MAX_ROUNDS];
    int failed = errors != 0;
    for (int i = 0; i < pairs; i++) {
        for (int round = 0; round < rounds; round++) ratios[i][round] = pair[i].ns[round] / pair[0].ns[round];
        qsort(ratios[i], (size_t)rounds, sizeof ratios[i][0], ascending);
    }
    for (int i = 0; i < pairs; i++) {
        Pair *p = &pair[i];
        qsort(p->ns, (size_t)rounds, sizeof p->ns[0], ascending);
        double median = median_of(p->ns, rounds), paired = median_of(ratios[i], rounds);
        if (i == 0) first = median;
        double off = fmax(fabs(p->pose[0] - pair[0].pose[0]), fabs(p->pose[1] - pair[0].pose[1]));
        printf("pair %d %s: median %.0f ns per macro step (rounds %.0f to %.0f), %.2fx the first pair (median of "
               "the rounds' ratios %.2fx); worst status %d; final pose (%.9f, %.9f, %.9f), %.3g m from the first "
               "pair's\n",
               i + 1, argv[2 + 2 * i], median, p->ns[0], p->ns[rounds - 1], median / first, paired, p->worst,
               p->pose[0], p->pose[1], p->pose[2], off);
        failed |= p->worst > 1 || !(off <= 1e-9);
    }
    for (int i = 0; i < pairs; i++) close_library(pair[i].reg.lib), close_library(pair[i].plant.lib);
    return failed;
}
