# Sourced by the CLI tests: a small SUMO scenario on the 300 m deck of
# tests/data/short-deck.yaml, built with netconvert. The road runs from
# x = -200 to 500 m (the deck from 0 to 300 m), two lanes each way, and a
# flow of ten cars of one vehicle type drives it.
#   small_net DIR N [two-way]
# N > 0: every node, edge, type and flow id padded to N characters.
# two-way: a second carriageway towards A1 (the axis's reverse_edges), the
# type in an additional file (t.add.xml), the routes gzipped (r.rou.xml.gz)
# and a flow each way.
# Needs $src (the source folder) and netconvert; sets fail=1 on an error.
pad() { local s=$1; while [ ${#s} -lt "$2" ]; do s="${s}x"; done; printf '%s' "${s:0:$2}"; }

small_net() {
  local d=$1 n=$2 two=${3:-} w=w a=a1 b=a2 e=e app=app deck=deck ex=exit type=car_t flow=cars
  if [ "$n" -gt 0 ]; then
    w=$(pad nw "$n"); a=$(pad na "$n"); b=$(pad nb "$n"); e=$(pad ne "$n")
    app=$(pad app "$n"); deck=$(pad deck "$n"); ex=$(pad exit "$n"); type=$(pad type "$n"); flow=$(pad flow "$n")
  fi
  mkdir -p "$d"
  printf '<nodes><node id="%s" x="-200" y="0"/><node id="%s" x="0" y="0"/><node id="%s" x="300" y="0"/><node id="%s" x="500" y="0"/></nodes>\n' \
    "$w" "$a" "$b" "$e" > "$d/n.nod.xml"
  {
    printf '<edges>\n'
    printf '<edge id="%s" from="%s" to="%s" numLanes="2" speed="25"/>\n' "$app" "$w" "$a" "$deck" "$a" "$b" "$ex" "$b" "$e"
    [ -n "$two" ] && printf '<edge id="%s_b" from="%s" to="%s" numLanes="2" speed="25"/>\n' "$ex" "$e" "$b" "$deck" "$b" "$a" "$app" "$a" "$w"
    printf '</edges>\n'
  } > "$d/n.edg.xml"
  netconvert --node-files "$d/n.nod.xml" --edge-files "$d/n.edg.xml" -o "$d/n.net.xml" --no-turnarounds true --offset.disable-normalization true > "$d/netconvert.log" 2>&1 \
    || { echo "FAIL: netconvert ($d)"; tail -3 "$d/netconvert.log"; fail=1; }
  local vtype
  vtype=$(printf '<vType id="%s" vClass="passenger" length="4.5" maxSpeed="25" sigma="0"/>' "$type")
  local flows
  flows=$(printf '<flow id="%s" type="%s" begin="0" end="20" period="2" from="%s" to="%s" departLane="random" departSpeed="max"/>' \
    "$flow" "$type" "$app" "$ex")
  if [ -n "$two" ]; then
    flows="$flows$(printf '\n<flow id="%s_b" type="%s" begin="1" end="21" period="2" from="%s_b" to="%s_b" departLane="random" departSpeed="max"/>' \
      "$flow" "$type" "$ex" "$app")"
    printf '<additional>%s</additional>\n' "$vtype" > "$d/t.add.xml"
    printf '<routes>\n%s\n</routes>\n' "$flows" | gzip -n > "$d/r.rou.xml.gz"
    printf '<configuration><input><net-file value="n.net.xml"/><additional-files value="t.add.xml"/><route-files value="r.rou.xml.gz"/></input><time><step-length value="0.1"/></time></configuration>\n' > "$d/c.sumocfg"
  else
    printf '<routes>%s\n%s</routes>\n' "$vtype" "$flows" > "$d/r.rou.xml"
    printf '<configuration><input><net-file value="n.net.xml"/><route-files value="r.rou.xml"/></input><time><step-length value="0.1"/></time></configuration>\n' > "$d/c.sumocfg"
  fi
  awk -v deck="$deck" -v two="$two" '/^traffic:/ {exit} /^name:/ {print "name: small-net"; next} {print}
       /^bridge:/ {print "  axis:"; print "    points_m: [[0, 0], [300, 0]]"; print "    edges: [" deck "]";
                   if (two) print "    reverse_edges: [" deck "_b]"}' \
    "$src/tests/data/short-deck.yaml" > "$d/s.yaml"
  printf 'traffic:\n  kind: sumo\n  sumocfg: c.sumocfg\nvehicles:\n  - {match: %s, model: car}\nanalysis:\n  duration_s: 40\n' "$type" >> "$d/s.yaml"
}
