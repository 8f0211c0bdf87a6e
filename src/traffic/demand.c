/* Demand from traffic counts (traffic.counts; docs/traffic.md, "Demand from
 * counts"): the hourly counts per direction and vehicle class of one hour are
 * turned into SUMO routes by SUMO's own tools. Candidate routes come from the
 * scenario (counts.routes) or from findAllRoutes.py between the network's
 * entries and exits; routeSampler.py then picks, once per class, as many
 * vehicles as counted on the deck's first edge of each direction, with the
 * class's vehicle type (--attributes). Both run under Debian's /usr/bin/python3
 * (routeSampler imports numpy: python3-numpy). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "wvbi/io.h"
#include "wvbi/traffic.h"

/* ---- the counts file ---------------------------------------------------------- */

void wvbi_traffic_counts_free(wvbi_traffic_counts *c) {
  if (!c) return;
  for (size_t i = 0; i < c->n; i++) free(c->rows[i].cls);
  free(c->rows);
  memset(c, 0, sizeof *c);
}

int wvbi_traffic_counts_read(const char *csv, wvbi_traffic_counts *out, wvbi_error *err) {
  memset(out, 0, sizeof *out);
  wvbi_csv_table t;
  int rc = wvbi_io_csv_read(csv, &t, err);
  if (rc) return rc;
  static const char *const cols[4] = {"hour", "direction", "class", "vehicles"};
  long ci[4];
  for (int k = 0; k < 4; k++)
    if ((ci[k] = wvbi_io_csv_column(&t, cols[k])) < 0) {
      rc = wvbi_error_set(err, WVBI_EINPUT, "%s:1: expected the columns hour,direction,class,vehicles (missing %s)",
                          csv, cols[k]);
      goto done;
    }
  out->rows = calloc(t.n_rows + 1, sizeof *out->rows);
  if (!out->rows) {
    rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    goto done;
  }
  for (size_t r = 0; r < t.n_rows; r++) {
    wvbi_traffic_count *c = &out->rows[out->n++];
    c->line = t.line[r];
    double h, v;
    if ((rc = wvbi_io_csv_get_double(&t, r, (size_t)ci[0], &h, err)) ||
        (rc = wvbi_io_csv_get_double(&t, r, (size_t)ci[3], &v, err)))
      goto done;
    const char *dir = t.rows[r][ci[1]], *cls = t.rows[r][ci[2]];
    const char *bad = NULL;
    if (!(h >= 0 && h <= 23 && h == floor(h)))
      bad = "hour: expected an hour of the day 0..23";
    else if (strcmp(dir, "forward") != 0 && strcmp(dir, "backward") != 0)
      bad = "direction: expected forward (towards A2) or backward";
    else if (!cls[0])
      bad = "class: expected a SUMO vehicle type id";
    else if (!(v >= 0 && v == floor(v) && v < 1e7))
      bad = "vehicles: expected a count >= 0";
    if (bad) {
      rc = wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: %s, found %s", csv, t.line[r], bad,
                          t.rows[r][ci[bad[0] == 'h'   ? 0
                                       : bad[0] == 'd' ? 1
                                       : bad[0] == 'c' ? 2
                                                       : 3]]);
      goto done;
    }
    c->hour = (int)h;
    c->direction = dir[0] == 'f' ? 1 : -1;
    if (!(c->cls = strdup(cls))) {
      rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
      goto done;
    }
    c->vehicles = (long)v;
    for (size_t q = 0; q + 1 < out->n; q++)
      if (out->rows[q].hour == c->hour && out->rows[q].direction == c->direction &&
          strcmp(out->rows[q].cls, cls) == 0) {
        rc = wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: hour %d, %s, class %s: counted twice (first on line %zu)", csv,
                            t.line[r], c->hour, dir, cls, out->rows[q].line);
        goto done;
      }
  }
done:
  wvbi_io_csv_table_free(&t);
  if (rc) wvbi_traffic_counts_free(out);
  return rc;
}

/* ---- running SUMO's tools ------------------------------------------------------ */

/* Runs argv (no shell) with stdout and stderr into log; non-zero exit is an
 * error quoting the log's end. */
static int run_tool(char *const argv[], const char *log, wvbi_error *err) {
  fflush(stdout);
  fflush(stderr);
  long child = 0;
  const int e = wvbi_core_spawn(argv, NULL, log, &child);
  if (e) return wvbi_error_set(err, WVBI_EIO, "%s: cannot start %s: %s", argv[1], argv[0], strerror(e));
  int st = 0;
  const int w = wvbi_core_spawn_wait(child, &st);
  if (w == EINTR) return wvbi_error_set(err, WVBI_EIO, "%s interrupted (log %s)", argv[1], log);
  if (w) return wvbi_error_set(err, WVBI_EIO, "%s: %s", argv[1], strerror(w));
  if (WIFEXITED(st) && WEXITSTATUS(st) == 0) return WVBI_OK;
  char tail[600] = "";
  FILE *f = fopen(log, "r");
  if (f) {
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, n > 500 ? n - 500 : 0, SEEK_SET);
    size_t k = fread(tail, 1, sizeof tail - 1, f);
    tail[k] = '\0';
    fclose(f);
  }
  if (WIFEXITED(st) && WEXITSTATUS(st) == 127)
    return wvbi_error_set(err, WVBI_EIO, "%s: cannot run %s (Debian packages python3, sumo-tools)", argv[1], argv[0]);
  return wvbi_error_set(err, WVBI_EIO, "%s failed (log %s): ...%s", argv[1], log, tail);
}

static const char *sumo_tools(char *buf, size_t n) {
  const char *home = getenv("SUMO_HOME");
  snprintf(buf, n, "%s/tools", home && home[0] ? home : "/usr/share/sumo");
  return buf;
}

/* s with XML's five special characters escaped, for an attribute (caller frees). */
static char *xml_escaped(const char *s) {
  size_t n = 1;
  for (const char *p = s; *p; p++) n += strchr("&<>\"'", *p) ? 6 : 1;
  char *d = malloc(n), *q = d;
  if (!d) return NULL;
  for (const char *p = s; *p; p++) {
    const char *e = *p == '&'    ? "&amp;"
                    : *p == '<'  ? "&lt;"
                    : *p == '>'  ? "&gt;"
                    : *p == '"'  ? "&quot;"
                    : *p == '\'' ? "&apos;"
                                 : NULL;
    if (e)
      q += strlen(strcpy(q, e));
    else
      *q++ = *p;
  }
  *q = '\0';
  return d;
}

static int write_file(const char *path, const char *text, wvbi_error *err) {
  return wvbi_io_write_text(path, text, err);
}

/* The network's entries (edges no link leads to) and exits (edges without
 * links), internal edges left out, each list space separated. */
static int ends(const wvbi_traffic_net *net, char **sources, char **sinks, wvbi_error *err) {
  size_t cap = 1;
  for (size_t i = 0; i < net->n_lanes; i++) cap += strlen(net->lanes[i].edge) + 1;
  *sources = calloc(cap, 1);
  *sinks = calloc(cap, 1);
  if (!*sources || !*sinks) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  for (size_t i = 0; i < net->n_lanes; i++) {
    const wvbi_traffic_net_lane *l = &net->lanes[i];
    if (l->edge[0] == ':' || l->index != 0) continue; /* one lane per edge */
    int has_next = 0, reached = 0;
    for (size_t j = 0; j < net->n_lanes; j++) {
      if (strcmp(net->lanes[j].edge, l->edge) == 0) has_next |= net->lanes[j].next[0] != '\0';
      const char *p = net->lanes[j].next;
      const size_t k = strlen(l->edge);
      for (const char *q = strstr(p, l->edge); q && !reached; q = strstr(q + 1, l->edge))
        reached = (q == p || q[-1] == ' ') && (q[k] == ' ' || q[k] == '\0');
    }
    if (!reached) {
      strcat(*sources, (*sources)[0] ? " " : "");
      strcat(*sources, l->edge);
    }
    if (!has_next) {
      strcat(*sinks, (*sinks)[0] ? " " : "");
      strcat(*sinks, l->edge);
    }
  }
  return WVBI_OK;
}

static void join(char *out, size_t n, const char *list) {
  /* findAllRoutes takes comma separated edges */
  snprintf(out, n, "%s", list);
  for (char *p = out; *p; p++)
    if (*p == ' ') *p = ',';
}

/* The counts of the scenario's hour read and checked against SUMO: each
 * class a vehicle type of the configuration, some counts in the hour, a
 * net-file (what a demand needs; file:line of the counts). net and types
 * are SUMO's (the caller frees them). */
static int counts_prepare(const wvbi_scenario *s, wvbi_traffic_counts *counts, wvbi_traffic_net *net, char **types,
                          wvbi_error *err) {
  const wvbi_scenario_counts *k = &s->counts;
  memset(net, 0, sizeof *net);
  *types = NULL;
  if (!k->file) return wvbi_error_set(err, WVBI_EINPUT, "%s: traffic.counts is not given", s->path);
  if (!s->axis.n_edges || !s->axis.n_reverse_edges)
    return wvbi_error_set(err, WVBI_EINPUT,
                          "%s: traffic.counts: the counts are per direction on the deck: bridge.axis.edges and "
                          "reverse_edges must name the deck's edges (the first of each counts)",
                          s->path);
  int rc = wvbi_traffic_counts_read(k->file, counts, err);
  if (rc) return rc;
  if ((rc = wvbi_traffic_net_load(s, net, types, err))) return rc;
  size_t n_hour = 0;
  for (size_t i = 0; i < counts->n && !rc; i++) {
    const wvbi_traffic_count *c = &counts->rows[i];
    char *want = wvbi_core_format("\n%s\n", c->cls), *all = wvbi_core_format("\n%s", *types);
    const int known = want && all && strstr(all, want) != NULL;
    if (!want || !all) rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    free(want);
    free(all);
    if (!rc && !known) {
      char list[512];
      snprintf(list, sizeof list, "%s", *types);
      for (char *p = list; *p; p++)
        if (*p == '\n') *p = ' ';
      rc =
          wvbi_error_set(err, WVBI_EINPUT,
                         "%s: traffic.counts.file: %s:%zu: class '%s' has no vehicle type in the SUMO configuration %s "
                         "(its types: %s)",
                         s->path, k->file, c->line, c->cls, s->traffic.sumocfg, list);
    }
    n_hour += c->hour == k->hour;
  }
  if (!rc && !n_hour)
    rc = wvbi_error_set(err, WVBI_EINPUT, "%s: traffic.counts.hour: %s has no counts for hour %d", s->path, k->file,
                        k->hour);
  if (!rc && !net->net_file[0])
    rc = wvbi_error_set(err, WVBI_EINPUT, "%s: traffic.sumocfg: SUMO names no net-file", s->path);
  return rc;
}

int wvbi_traffic_counts_check(const wvbi_scenario *s, wvbi_error *err) {
  wvbi_traffic_counts counts = {0};
  wvbi_traffic_net net;
  char *types = NULL;
  const int rc = counts_prepare(s, &counts, &net, &types, err);
  free(types);
  wvbi_traffic_net_free(&net);
  wvbi_traffic_counts_free(&counts);
  return rc;
}

int wvbi_traffic_demand_build(const wvbi_scenario *s, const char *dir, char *routes, size_t n_routes, char *report,
                              size_t n_report, wvbi_error *err) {
  routes[0] = '\0';
  if (report && n_report) report[0] = '\0';
  const wvbi_scenario_counts *k = &s->counts;
  wvbi_traffic_counts counts = {0};
  wvbi_traffic_net net;
  char *types = NULL, *sources = NULL, *sinks = NULL;
  int rc = counts_prepare(s, &counts, &net, &types, err);
  if (rc) goto done;
  char tools[4200], tool[4400], cand[4400], log[4400];
  sumo_tools(tools, sizeof tools);
  /* candidate routes */
  if (k->routes) {
    snprintf(cand, sizeof cand, "%s", k->routes);
  } else {
    if ((rc = ends(&net, &sources, &sinks, err))) goto done;
    snprintf(cand, sizeof cand, "%s/candidates.rou.xml", dir);
    snprintf(tool, sizeof tool, "%s/findAllRoutes.py", tools);
    snprintf(log, sizeof log, "%s/findAllRoutes.log", dir);
    const size_t ns = strlen(sources) + 1, nt = strlen(sinks) + 1;
    char *src = malloc(ns), *dst = malloc(nt);
    if (!src || !dst) {
      free(src);
      free(dst);
      rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
      goto done;
    }
    join(src, ns, sources);
    join(dst, nt, sinks);
    char *argv[] = {"/usr/bin/python3", tool, "-n", net.net_file, "-s", src, "-t", dst, "-o", cand, NULL};
    rc = run_tool(argv, log, err);
    free(src);
    free(dst);
    if (rc) goto done;
  }
  /* one routeSampler run per class: its counts on the deck's first edge of each direction */
  char seed[32];
  snprintf(seed, sizeof seed, "%llu", (unsigned long long)(s->analysis.seed % 2147483647ull));
  size_t used = 0;
  int wrote = 0;
  long total = 0;
  for (size_t i = 0; i < counts.n; i++) {
    const wvbi_traffic_count *c = &counts.rows[i];
    if (c->hour != k->hour) continue;
    int first = 1;
    for (size_t j = 0; j < i; j++)
      first &= !(counts.rows[j].hour == k->hour && strcmp(counts.rows[j].cls, c->cls) == 0);
    if (!first) continue;
    long nf = 0, nb = 0;
    for (size_t j = i; j < counts.n; j++)
      if (counts.rows[j].hour == k->hour && strcmp(counts.rows[j].cls, c->cls) == 0)
        *(counts.rows[j].direction > 0 ? &nf : &nb) = counts.rows[j].vehicles;
    if (nf + nb == 0) continue;
    total += nf + nb;
    /* files named by the class (demand_<class>.rou.xml), or by its line in the counts when its id is no plain
     * file name */
    char tag[32];
    const int plain = strlen(c->cls) <= 200 &&
                      strspn(c->cls, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                     "0123456789_-.") == strlen(c->cls) &&
                      c->cls[0] != '.';
    snprintf(tag, sizeof tag, "line%zu", c->line);
    const char *name = plain ? c->cls : tag;
    char *data = wvbi_core_format("%s/counts_%s.xml", dir, name),
         *out = wvbi_core_format("%s/demand_%s.rou.xml", dir, name);
    char *fwd = xml_escaped(s->axis.edges[0]), *bwd = xml_escaped(s->axis.reverse_edges[0]);
    char *text = fwd && bwd ? wvbi_core_format("<data>\n    <interval id=\"h%02d\" begin=\"0\" end=\"3600\">\n"
                                               "        <edge id=\"%s\" entered=\"%ld\"/>\n        <edge id=\"%s\" "
                                               "entered=\"%ld\"/>\n    </interval>\n</data>\n",
                                               k->hour, fwd, nf, bwd, nb)
                            : NULL;
    char *cls = xml_escaped(c->cls);
    char *attrs = cls ? wvbi_core_format("type=\"%s\" departLane=\"best\" departSpeed=\"max\"", cls) : NULL;
    char *prefix = wvbi_core_format("%s.", c->cls);
    snprintf(log, sizeof log, "%s/routeSampler_%s.log", dir, plain ? c->cls : tag);
    snprintf(tool, sizeof tool, "%s/routeSampler.py", tools);
    if (!data || !out || !text || !attrs || !prefix) rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    if (!rc) rc = write_file(data, text, err);
    char *argv[] = {"/usr/bin/python3",
                    tool,
                    "-r",
                    cand,
                    "-d",
                    data,
                    "-o",
                    out,
                    "--prefix",
                    prefix,
                    "-a",
                    attrs,
                    "-s",
                    seed,
                    "-b",
                    "0",
                    "-e",
                    "3600",
                    NULL};
    if (!rc) rc = run_tool(argv, log, err);
    const size_t len = out ? strlen(out) : 0;
    if (!rc && used + len + 2 > n_routes) rc = wvbi_error_set(err, WVBI_EINPUT, "%s: too many route files", s->path);
    if (!rc) {
      if (wrote++) routes[used++] = ',';
      memcpy(routes + used, out, len + 1);
      used += len;
    }
    free(data);
    free(out);
    free(fwd);
    free(bwd);
    free(text);
    free(cls);
    free(attrs);
    free(prefix);
    if (rc) goto done;
  }
  if (report && n_report)
    snprintf(report, n_report, "demand from %s, hour %d: %ld vehicles in %d classes (routeSampler)", k->file, k->hour,
             total, wrote);
  if (!wrote)
    rc = wvbi_error_set(err, WVBI_EINPUT, "%s: traffic.counts: no vehicle counted in hour %d", s->path, k->hour);
done:
  free(types);
  free(sources);
  free(sinks);
  wvbi_traffic_net_free(&net);
  wvbi_traffic_counts_free(&counts);
  return rc;
}

void wvbi_traffic_demand_remove(const char *dir) { wvbi_core_remove_dir(dir); }
