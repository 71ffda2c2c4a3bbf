/* report_html.c - index.html: one self-contained offline page.
 *
 * The bracket (or league table and margin heat map) is written as static
 * HTML, so it shows even without scripts; a small inline script draws, for
 * the chosen match, the curves (x, activations, forces) and an animation of
 * the block and the two muscles coloured by activation as SIMM does (blue at
 * 0 to red at 1). Safety: every untrusted string is made valid UTF-8 and
 * HTML-escaped; the embedded data is JSON with '<', '>' and '&' written as
 * \u escapes, so no entry name can close the script element; a Content
 * Security Policy forbids any network access. */
#include "report_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Page data: this many matches at most carry curves (a big league would
 * otherwise make a page no browser opens); heat map up to this many entries. */
#define PAGE_MAX_CURVE_MATCHES 2000
#define PAGE_MAX_HEATMAP_ENTRIES 200

/* Escaped text of untrusted s. */
static void esc(tow_strbuf *b, const char *s)
{
    char *clean = tow_utf8_clean(s);
    for (const char *p = clean ? clean : "?"; *p; p++) {
        switch (*p) {
        case '&':  tow_strbuf_puts(b, "&amp;"); break;
        case '<':  tow_strbuf_puts(b, "&lt;"); break;
        case '>':  tow_strbuf_puts(b, "&gt;"); break;
        case '"':  tow_strbuf_puts(b, "&quot;"); break;
        case '\'': tow_strbuf_puts(b, "&#39;"); break;
        default:   tow_strbuf_add(b, p, 1);
        }
    }
    free(clean);
}

static const char *page_css =
    "body{font-family:system-ui,sans-serif;margin:1.5em;color:#222;background:#fafafa}"
    "h1{margin:0 0 .2em}h2{margin-top:1.5em;border-bottom:1px solid #ccc}"
    ".champion{font-size:1.3em;margin:.5em 0}"
    ".bracket{display:flex;gap:1.2em;align-items:stretch;overflow-x:auto;padding:.5em 0}"
    ".round{display:flex;flex-direction:column;min-width:13em}"
    ".col{display:flex;flex-direction:column;justify-content:space-around;flex:1}"
    ".round h3{margin:0 0 .4em;font-size:.95em;color:#555}"
    ".match{border:1px solid #999;border-radius:4px;background:#fff;margin:.35em 0;cursor:pointer}"
    ".match:hover,.match.sel{border-color:#c00;box-shadow:0 0 0 2px #fcc}"
    ".match.bye{cursor:default;opacity:.75}"
    ".side{padding:.15em .4em;white-space:nowrap;overflow:hidden;text-overflow:ellipsis}"
    ".side+.side{border-top:1px solid #ddd}.side.win{font-weight:bold}"
    ".x1{font-size:.75em;color:#666;padding:0 .4em .2em}"
    ".final{font-weight:bold;border:2px solid #c90;padding:.4em;border-radius:4px;background:#fff8e0}"
    "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:.15em .45em;text-align:right}"
    "th{background:#eee}td.l,th.l{text-align:left}"
    ".heat td{font-size:.75em;min-width:3.2em}"
    "#charts svg,#anim{background:#fff;border:1px solid #ccc;margin:.3em .3em 0 0}"
    "#controls{margin:.5em 0}#controls input[type=range]{width:24em;vertical-align:middle}";

/* The viewer script. Reads only the embedded JSON; builds nodes with
 * createElementNS and textContent, never innerHTML, so data stays data. */
static const char *page_js =
    "(function(){\n"
    "var D=JSON.parse(document.getElementById('tow-data').textContent);\n"
    "var NS='http://www.w3.org/2000/svg';\n"
    "function el(n,a,p){var e=document.createElementNS(NS,n);for(var k in a)e.setAttribute(k,a[k]);if(p)p.appendChild(e);return e;}\n"
    "function col(a){a=Math.max(0,Math.min(1,a));return 'rgb('+Math.round(255*a)+',0,'+Math.round(255*(1-a))+')';}\n"
    "var sel=document.getElementById('match-select'),charts=document.getElementById('charts');\n"
    "var anim=document.getElementById('anim'),slider=document.getElementById('time'),play=document.getElementById('play');\n"
    "var info=document.getElementById('match-info'),cur=null,k=0,timer=null,cursors=[];\n"
    "function chart(title,unit,t,series){\n"
    " var W=330,H=190,L=52,R=8,T=20,B=28,svg=el('svg',{width:W,height:H,'class':'chart'},charts);\n"
    " var lo=Infinity,hi=-Infinity;series.forEach(function(s){s.y.forEach(function(v){if(v<lo)lo=v;if(v>hi)hi=v;});});\n"
    " if(!(hi>lo)){hi=lo+1;lo=lo-1;} var t0=t[0],t1=t[t.length-1]||1;\n"
    " function X(v){return L+(W-L-R)*(v-t0)/((t1-t0)||1);} function Y(v){return T+(H-T-B)*(hi-v)/(hi-lo);}\n"
    " el('text',{x:L,y:14,'font-size':12,'font-weight':'bold'},svg).textContent=title+(unit?' ('+unit+')':'');\n"
    " el('line',{x1:L,y1:T,x2:L,y2:H-B,stroke:'#888'},svg);el('line',{x1:L,y1:H-B,x2:W-R,y2:H-B,stroke:'#888'},svg);\n"
    " [lo,hi].forEach(function(v){el('text',{x:L-4,y:Y(v)+4,'font-size':10,'text-anchor':'end'},svg).textContent=v.toPrecision(3);});\n"
    " if(lo<0&&hi>0)el('line',{x1:L,y1:Y(0),x2:W-R,y2:Y(0),stroke:'#ccc','stroke-dasharray':'3,3'},svg);\n"
    " el('text',{x:W-R,y:H-8,'font-size':10,'text-anchor':'end'},svg).textContent='t (s)';\n"
    " [t0,t1].forEach(function(v){el('text',{x:X(v),y:H-B+12,'font-size':10,'text-anchor':'middle'},svg).textContent=v.toFixed(2);});\n"
    " series.forEach(function(s,i){var p=[];for(var j=0;j<t.length;j++)p.push(X(t[j]).toFixed(1)+','+Y(s.y[j]).toFixed(1));\n"
    "  el('polyline',{points:p.join(' '),fill:'none',stroke:s.c,'stroke-width':1.5},svg);\n"
    "  el('text',{x:L+6+i*130,y:T+12,'font-size':10,fill:s.c},svg).textContent=s.n;});\n"
    " var c=el('line',{x1:L,y1:T,x2:L,y2:H-B,stroke:'#0a0'},svg);c.X=X;cursors.push(c);}\n"
    "function frame(i){if(!cur)return;k=i;var m=cur,x=m.x[i],a0=m.a[0][i],a1=m.a[1][i],S=1000;\n"
    " var bl=(0.3+x)*S,br=(0.4+x)*S;\n"
    " m1.setAttribute('x2',bl);m1.setAttribute('stroke',col(a0));m2.setAttribute('x1',br);m2.setAttribute('stroke',col(a1));\n"
    " blk.setAttribute('x',bl);lab.textContent='t = '+m.t[i].toFixed(3)+' s   x = '+(1000*x).toFixed(2)+' mm   a = '+a0.toFixed(2)+' / '+a1.toFixed(2);\n"
    " cursors.forEach(function(c){var v=c.X(m.t[i]);c.setAttribute('x1',v);c.setAttribute('x2',v);});slider.value=i;}\n"
    "var S=1000;el('rect',{x:0,y:20,width:8,height:100,fill:'#555'},anim);el('rect',{x:692,y:20,width:8,height:100,fill:'#555'},anim);\n"
    "el('line',{x1:350,y1:10,x2:350,y2:130,stroke:'#bbb','stroke-dasharray':'4,4'},anim);\n"
    "var m1=el('line',{x1:8,y1:70,x2:300,y2:70,stroke:col(0),'stroke-width':18,'stroke-linecap':'butt'},anim);\n"
    "var m2=el('line',{x1:400,y1:70,x2:692,y2:70,stroke:col(0),'stroke-width':18},anim);\n"
    "var blk=el('rect',{x:300,y:35,width:100,height:70,fill:'#d9b36c',stroke:'#7a5a1a'},anim);\n"
    "var lab=el('text',{x:350,y:150,'font-size':13,'text-anchor':'middle'},anim);\n"
    "var n1=el('text',{x:12,y:14,'font-size':12},anim),n2=el('text',{x:688,y:14,'font-size':12,'text-anchor':'end'},anim);\n"
    "function show(i){var m=D.matches[i];if(!m)return;cur=m;while(charts.firstChild)charts.removeChild(charts.firstChild);cursors=[];\n"
    " var L=D.entries[m.left],R=D.entries[m.right];\n"
    " info.textContent=m.title+': x(1) = '+(1000*m.x1).toFixed(3)+' mm, winner '+D.entries[m.winner].id+(m.tiebreak!=='none'?' (tie-break: '+m.tiebreak+')':'');\n"
    " n1.textContent='muscle 1: '+L.id;n2.textContent='muscle 2: '+R.id;\n"
    " document.querySelectorAll('.match.sel').forEach(function(e){e.classList.remove('sel');});\n"
    " var box=document.getElementById('match-'+i);if(box)box.classList.add('sel');\n"
    " if(!m.t||!m.t.length){charts.textContent='(no curves: run without --no-motion)';cur=null;return;}\n"
    " chart('block position x','m',m.t,[{n:'x',y:m.x,c:'#000'}]);\n"
    " chart('activation','',m.t,[{n:L.id,y:m.a[0],c:'#06c'},{n:R.id,y:m.a[1],c:'#c60'}]);\n"
    " chart('tendon force','N',m.t,[{n:L.id,y:m.f[0],c:'#06c'},{n:R.id,y:m.f[1],c:'#c60'}]);\n"
    " slider.max=m.t.length-1;frame(0);}\n"
    "function stop(){if(timer){clearInterval(timer);timer=null;}play.textContent='play';}\n"
    "play.addEventListener('click',function(){if(timer){stop();return;}if(!cur)return;if(k>=cur.t.length-1)k=0;\n"
    " play.textContent='pause';timer=setInterval(function(){if(k>=cur.t.length-1){stop();return;}frame(k+1);},20);});\n"
    "slider.addEventListener('input',function(){stop();frame(+slider.value);});\n"
    "sel.addEventListener('change',function(){stop();show(+sel.value);});\n"
    "document.querySelectorAll('[data-match]').forEach(function(e){e.addEventListener('click',function(){stop();sel.value=e.getAttribute('data-match');show(+sel.value);});});\n"
    "if(D.matches.length){show(D.matches.length-1);sel.value=D.matches.length-1;}\n"
    "document.body.setAttribute('data-ready','1');\n"
    "})();\n";

/* The matches of the page, in results.json order. */
typedef struct {
    const tow_bracket_match *m;     /* first match */
    int count;                      /* how many */
} match_list;

static match_list page_matches(const tow_report *rep)
{
    match_list l = {NULL, 0};
    if (rep->bracket) {
        l.m = rep->bracket->matches;
        l.count = rep->bracket->match_count;
    } else if (rep->league) {
        l.m = rep->league->matches;
        l.count = rep->league->match_count;
    }
    return l;
}

static void match_title(char *buf, size_t size, const tow_report *rep,
                        const tow_bracket_match *m)
{
    if (m->round > 0)
        snprintf(buf, size, "round %d, match %d: %s vs %s", m->round, m->index + 1,
                 rep->entries[m->left].id, rep->entries[m->right].id);
    else
        snprintf(buf, size, "match %d: %s vs %s", m->index + 1, rep->entries[m->left].id,
                 rep->entries[m->right].id);
}

/* The embedded data; '<', '>' and '&' escaped so the text cannot end the
 * script element or start a comment, whatever the names are. */
static void page_data(tow_strbuf *b, const tow_report *rep)
{
    json_t *root = json_object(), *ents = json_array(), *ms = json_array();
    for (int i = 0; i < rep->entry_count; i++) {
        json_t *o = json_object();
        json_object_set_new(o, "id", json_string(rep->entries[i].id));
        json_object_set_new(o, "muscle", jstr(rep->entries[i].muscle_name));
        json_object_set_new(o, "seed", json_integer(rep->entries[i].seed));
        json_array_append_new(ents, o);
    }
    match_list l = page_matches(rep);
    for (int i = 0; i < l.count; i++) {
        const tow_bracket_match *m = &l.m[i];
        const tow_trajectory *tr = &m->result.trajectory;
        char title[256];
        match_title(title, sizeof title, rep, m);
        json_t *o = json_object();
        json_object_set_new(o, "title", json_string(title));
        json_object_set_new(o, "left", json_integer(m->left));
        json_object_set_new(o, "right", json_integer(m->right));
        json_object_set_new(o, "winner", json_integer(m->winner));
        json_object_set_new(o, "x1", jnum(m->result.x1_m));
        json_object_set_new(o, "tiebreak", json_string(tow_match_tiebreak_name(m->result.tiebreak)));
        if (i < PAGE_MAX_CURVE_MATCHES && tr->count > 0) {
            json_t *t = json_array(), *x = json_array(), *a = json_array(), *f = json_array();
            json_t *a0 = json_array(), *a1 = json_array(), *f0 = json_array(), *f1 = json_array();
            for (int k = 0; k < tr->count; k++) {
                const tow_sample *s = &tr->rows[k];
                json_array_append_new(t, jnum(s->time_s));
                json_array_append_new(x, jnum(s->x_m));
                json_array_append_new(a0, jnum(s->activation[0]));
                json_array_append_new(a1, jnum(s->activation[1]));
                json_array_append_new(f0, jnum(s->tendon_force_N[0]));
                json_array_append_new(f1, jnum(s->tendon_force_N[1]));
            }
            json_array_append_new(a, a0);
            json_array_append_new(a, a1);
            json_array_append_new(f, f0);
            json_array_append_new(f, f1);
            json_object_set_new(o, "t", t);
            json_object_set_new(o, "x", x);
            json_object_set_new(o, "a", a);
            json_object_set_new(o, "f", f);
        }
        json_array_append_new(ms, o);
    }
    json_object_set_new(root, "entries", ents);
    json_object_set_new(root, "matches", ms);
    char *text = json_dumps(root, JSON_COMPACT | JSON_REAL_PRECISION(6) | JSON_ENSURE_ASCII);
    json_decref(root);
    if (!text) {
        b->failed = 1;
        return;
    }
    for (const char *p = text; *p; p++) {
        if (*p == '<')
            tow_strbuf_puts(b, "\\u003c");
        else if (*p == '>')
            tow_strbuf_puts(b, "\\u003e");
        else if (*p == '&')
            tow_strbuf_puts(b, "\\u0026");
        else
            tow_strbuf_add(b, p, 1);
    }
    free(text);
}

static const tow_bracket_match *find_match(const tow_bracket *br, int round, int l, int r, int *idx)
{
    for (int q = 0; q < br->match_count; q++)
        if (br->matches[q].round == round && br->matches[q].left == l &&
            br->matches[q].right == r) {
            *idx = q;
            return &br->matches[q];
        }
    return NULL;
}

static void side_html(tow_strbuf *b, const tow_report *rep, int e, int win)
{
    tow_strbuf_printf(b, "<div class=\"side%s\">", win ? " win" : "");
    if (e < 0) {
        tow_strbuf_puts(b, "<span class=\"byeside\">bye</span></div>");
        return;
    }
    tow_strbuf_printf(b, "(%d) ", rep->entries[e].seed);
    esc(b, rep->entries[e].id);
    tow_strbuf_puts(b, "</div>");
}

static void bracket_html(tow_strbuf *b, const tow_report *rep)
{
    const tow_bracket *br = rep->bracket;
    tow_strbuf_puts(b, "<h2>Bracket</h2>\n<div id=\"bracket\" class=\"bracket\">\n");
    for (int r = 1; r <= br->rounds; r++) {
        char name[32];
        if (r == br->rounds)
            snprintf(name, sizeof name, "Final");
        else if (r == br->rounds - 1)
            snprintf(name, sizeof name, "Semifinals");
        else
            snprintf(name, sizeof name, "Round %d", r);
        tow_strbuf_printf(b, "<div class=\"round\" data-round=\"%d\"><h3>%s</h3><div class=\"col\">\n",
                    r, name);
        int *lv = tow_bracket_level(br, r - 1);
        int pairs = (br->size >> (r - 1)) / 2;
        for (int k = 0; k < pairs; k++) {
            int l = lv[2 * k], rt = lv[2 * k + 1], idx = -1;
            if (l < 0 || rt < 0) {
                tow_strbuf_puts(b, "<div class=\"match bye\">");
                side_html(b, rep, l, l >= 0);
                side_html(b, rep, rt, rt >= 0);
                tow_strbuf_puts(b, "<div class=\"x1\">bye</div></div>\n");
                continue;
            }
            const tow_bracket_match *m = find_match(br, r, l, rt, &idx);
            if (!m)
                continue;
            tow_strbuf_printf(b, "<div class=\"match\" id=\"match-%d\" data-match=\"%d\">", idx, idx);
            side_html(b, rep, l, m->winner == l);
            side_html(b, rep, rt, m->winner == rt);
            tow_strbuf_printf(b, "<div class=\"x1\">x(1) = %+.3f mm", 1000.0 * m->result.x1_m);
            if (m->result.tiebreak != TOW_MATCH_TIEBREAK_NONE)
                tow_strbuf_printf(b, ", tie-break: %s", tow_match_tiebreak_name(m->result.tiebreak));
            if (!m->result.ok)
                tow_strbuf_puts(b, ", simulation failed");
            tow_strbuf_puts(b, "</div></div>\n");
        }
        tow_strbuf_puts(b, "</div></div>\n");
    }
    tow_strbuf_puts(b, "<div class=\"round\"><h3>Champion</h3><div class=\"col\">"
                 "<div class=\"final\" id=\"champion-box\">");
    if (br->champion >= 0)
        esc(b, rep->entries[br->champion].id);
    else
        tow_strbuf_puts(b, "none");
    tow_strbuf_puts(b, "</div></div></div>\n</div>\n");
}

/* Diverging colour of a pull: green when the row entry won, red when it lost. */
static void heat_colour(char *buf, size_t size, double pull, double scale)
{
    double v = scale > 0 ? pull / scale : 0.0;
    if (!isfinite(v))
        v = 0.0;
    v = v > 1 ? 1 : v < -1 ? -1 : v;
    int fade = (int)lround(255.0 * (1.0 - fabs(v)));
    if (v >= 0)
        snprintf(buf, size, "rgb(%d,255,%d)", fade, fade);
    else
        snprintf(buf, size, "rgb(255,%d,%d)", fade, fade);
}

static void league_html(tow_strbuf *b, const tow_report *rep)
{
    const tow_league *lg = rep->league;
    tow_strbuf_puts(b, "<h2>Standings</h2>\n<table id=\"standings\"><tr><th>rank</th>"
                 "<th class=\"l\">entry</th><th>points</th><th>won</th><th>tied</th>"
                 "<th>lost</th><th>head-to-head</th><th>total margin (mm)</th></tr>\n");
    for (int i = 0; i < lg->n; i++) {
        const tow_league_standing *s = &lg->standings[i];
        tow_strbuf_printf(b, "<tr><td>%d</td><td class=\"l\">", s->rank);
        esc(b, rep->entries[s->entry].id);
        tow_strbuf_printf(b, "</td><td>%.1f</td><td>%d</td><td>%d</td><td>%d</td><td>%.1f</td>"
                       "<td>%.3f</td></tr>\n", s->points, s->wins, s->ties, s->losses,
                    s->head_to_head, 1000.0 * s->total_margin_m);
    }
    tow_strbuf_puts(b, "</table>\n<h2>Margins</h2>\n");
    if (lg->n > PAGE_MAX_HEATMAP_ENTRIES) {
        tow_strbuf_printf(b, "<p>%d entries: the heat map is left out (more than %d); the matrix is "
                       "in results.json.</p>\n", lg->n, PAGE_MAX_HEATMAP_ENTRIES);
        return;
    }
    double scale = 0.0;
    for (size_t i = 0; i < (size_t)lg->n * lg->n; i++)
        if (isfinite(lg->pull_m[i]) && fabs(lg->pull_m[i]) > scale)
            scale = fabs(lg->pull_m[i]);
    tow_strbuf_puts(b, "<p>Cell (row, column): how far the row entry pulled the block toward its own "
                 "side at t = 1 s against the column entry, in mm (green: row won).</p>\n"
                 "<table id=\"heatmap\" class=\"heat\"><tr><th></th>");
    for (int j = 0; j < lg->n; j++) {
        tow_strbuf_puts(b, "<th>");
        esc(b, rep->entries[j].id);
        tow_strbuf_puts(b, "</th>");
    }
    tow_strbuf_puts(b, "</tr>\n");
    /* Match index of pair (i, j), i < j, in league order. */
    for (int i = 0; i < lg->n; i++) {
        tow_strbuf_puts(b, "<tr><th class=\"l\">");
        esc(b, rep->entries[i].id);
        tow_strbuf_puts(b, "</th>");
        for (int j = 0; j < lg->n; j++) {
            if (i == j) {
                tow_strbuf_puts(b, "<td></td>");
                continue;
            }
            int lo = i < j ? i : j, hi = i < j ? j : i;
            long idx = (long)lo * (2L * lg->n - lo - 1) / 2 + (hi - lo - 1);
            double pull = lg->pull_m[(size_t)i * lg->n + j];
            char colour[48];
            heat_colour(colour, sizeof colour, pull, scale);
            tow_strbuf_printf(b, "<td data-match=\"%ld\" style=\"background:%s\">%.1f</td>", idx,
                        colour, 1000.0 * pull);
        }
        tow_strbuf_puts(b, "</tr>\n");
    }
    tow_strbuf_puts(b, "</table>\n");
}

static void entrants_html(tow_strbuf *b, const tow_report *rep)
{
    tow_strbuf_printf(b, "<h2>Entrants</h2>\n<table id=\"entrants\"><tr><th>seed</th><th class=\"l\">"
                   "entry</th><th class=\"l\">file</th><th class=\"l\">muscle</th>"
                   "<th>qualifying pull (mm)</th></tr>\n");
    for (int s = 1; s <= rep->entry_count; s++)
        for (int i = 0; i < rep->entry_count; i++) {
            const tow_bracket_entry *e = &rep->entries[i];
            if (e->seed != s)
                continue;
            tow_strbuf_printf(b, "<tr><td>%d</td><td class=\"l\">", e->seed);
            esc(b, e->id);
            tow_strbuf_puts(b, "</td><td class=\"l\">");
            esc(b, e->file);
            tow_strbuf_puts(b, "</td><td class=\"l\">");
            esc(b, e->muscle_name);
            if (isfinite(e->qualifying_pull_m))
                tow_strbuf_printf(b, "</td><td>%.3f</td></tr>\n", 1000.0 * e->qualifying_pull_m);
            else
                tow_strbuf_puts(b, "</td><td>-</td></tr>\n");
        }
    tow_strbuf_puts(b, "</table>\n");
    tow_strbuf_printf(b, "<h2>Disqualified</h2>\n<ul id=\"disqualified\">\n");
    if (rep->disq_count == 0)
        tow_strbuf_puts(b, "<li>none</li>\n");
    for (int i = 0; i < rep->disq_count; i++) {
        const tow_excluded *d = &rep->disq[i];
        tow_strbuf_puts(b, "<li class=\"disq\"><b>");
        esc(b, d->file);
        tow_strbuf_puts(b, "</b><ul>");
        for (int k = 0; k < d->reason_count; k++) {
            tow_strbuf_puts(b, "<li>");
            esc(b, d->reasons[k]);
            tow_strbuf_puts(b, "</li>");
        }
        tow_strbuf_puts(b, "</ul></li>\n");
    }
    tow_strbuf_puts(b, "</ul>\n");
}

char *tow_report_html(const tow_report *rep)
{
    tow_strbuf b = {0};
    int league = rep->league != NULL;
    int champion = rep->bracket ? rep->bracket->champion
                   : (league && rep->league->n > 0 ? rep->league->standings[0].entry : -1);
    tow_strbuf_puts(&b, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
                  "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
                  "style-src 'unsafe-inline'; script-src 'unsafe-inline'\">\n");
    tow_strbuf_printf(&b, "<title>Tug of war %s</title>\n<style>%s</style></head>\n<body>\n",
                league ? "league" : "tournament", page_css);
    tow_strbuf_printf(&b, "<h1>Virtual muscle tug of war: %s</h1>\n", league ? "league" : "tournament");
    tow_strbuf_printf(&b, "<p>%d entrant%s, %d disqualified, seeding: %s.</p>\n", rep->entry_count,
                rep->entry_count == 1 ? "" : "s", rep->disq_count,
                rep->seeding ? rep->seeding : "name");
    tow_strbuf_puts(&b, "<div class=\"champion\" id=\"champion\">Champion: <b>");
    if (champion >= 0)
        esc(&b, rep->entries[champion].id);
    else
        tow_strbuf_puts(&b, "none");
    tow_strbuf_puts(&b, "</b></div>\n");
    if (rep->bracket)
        bracket_html(&b, rep);
    if (league)
        league_html(&b, rep);

    match_list l = page_matches(rep);
    tow_strbuf_puts(&b, "<h2>Match viewer</h2>\n<div id=\"viewer\"><select id=\"match-select\">\n");
    for (int i = 0; i < l.count; i++) {
        char title[256];
        match_title(title, sizeof title, rep, &l.m[i]);
        tow_strbuf_printf(&b, "<option value=\"%d\">", i);
        esc(&b, title);
        tow_strbuf_puts(&b, "</option>\n");
    }
    tow_strbuf_puts(&b, "</select>\n<p id=\"match-info\"></p>\n<div id=\"charts\"></div>\n"
                  "<svg id=\"anim\" width=\"700\" height=\"160\" viewBox=\"0 0 700 160\"></svg>\n"
                  "<div id=\"controls\"><button id=\"play\" type=\"button\">play</button> "
                  "<input id=\"time\" type=\"range\" min=\"0\" max=\"0\" value=\"0\"></div>\n"
                  "<p>Muscles are coloured by activation, blue at 0 to red at 1, as SIMM shows "
                  "them; the block is 0.1 m wide between supports 0.7 m apart.</p></div>\n");
    entrants_html(&b, rep);
    tow_strbuf_puts(&b, "<script type=\"application/json\" id=\"tow-data\">");
    page_data(&b, rep);
    tow_strbuf_printf(&b, "</script>\n<script>\n%s</script>\n</body></html>\n", page_js);
    return tow_strbuf_finish(&b);
}
