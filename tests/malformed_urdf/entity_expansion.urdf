<?xml version="1.0"?>
<!-- "billion laughs": entities that expand tenfold at each level; the DTD is refused, at its place -->
<!DOCTYPE robot [
  <!ENTITY a "aaaaaaaaaa">
  <!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">
  <!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;">
  <!ENTITY d "&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;">
]>
<robot name="&d;">
  <link name="base"/>
</robot>
