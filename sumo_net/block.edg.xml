<?xml version="1.0" encoding="UTF-8"?>
<!-- Edges of the courteous block. Ring lanes: *_in run clockwise (block curb on their right),
     *_out counter-clockwise (outer curb on their right). The N and S streets are split by their
     T-intersection, so N_in, N_out, S_in, S_out consist of two edges each (_0 then _1 in travel
     order). Stubs: entry_<junction>_<dir> runs towards the block, exit_<junction>_<dir> away.
     Every edge that ends at a junction has its stop line 2.0 m before the junction's border
     (stopOffset: clear of the right turns' swept domains, courteous.road.build). -->
<edges xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/edges_file.xsd">
    <!-- clockwise ring (inner lanes) -->
    <edge id="N_in_0" from="NW" to="NT" type="ring"><stopOffset value="2.00"/></edge>
    <edge id="N_in_1" from="NT" to="NE" type="ring"><stopOffset value="2.00"/></edge>
    <edge id="E_in" from="NE" to="SE" type="ring"><stopOffset value="2.00"/></edge>
    <edge id="S_in_0" from="SE" to="ST" type="ring"><stopOffset value="2.00"/></edge>
    <edge id="S_in_1" from="ST" to="SW" type="ring"><stopOffset value="2.00"/></edge>
    <edge id="W_in" from="SW" to="NW" type="ring"><stopOffset value="2.00"/></edge>
    <!-- counter-clockwise ring (outer lanes) -->
    <edge id="N_out_0" from="NE" to="NT" type="ring"><stopOffset value="2.00"/></edge>
    <edge id="N_out_1" from="NT" to="NW" type="ring"><stopOffset value="2.00"/></edge>
    <edge id="W_out" from="NW" to="SW" type="ring"><stopOffset value="2.00"/></edge>
    <edge id="S_out_0" from="SW" to="ST" type="ring"><stopOffset value="2.00"/></edge>
    <edge id="S_out_1" from="ST" to="SE" type="ring"><stopOffset value="2.00"/></edge>
    <edge id="E_out" from="SE" to="NE" type="ring"><stopOffset value="2.00"/></edge>
    <!-- entry stubs -->
    <edge id="entry_NW_N" from="NW_N_end" to="NW" type="stub"><stopOffset value="2.00"/></edge>
    <edge id="entry_NW_W" from="NW_W_end" to="NW" type="stub"><stopOffset value="2.00"/></edge>
    <edge id="entry_NE_N" from="NE_N_end" to="NE" type="stub"><stopOffset value="2.00"/></edge>
    <edge id="entry_NE_E" from="NE_E_end" to="NE" type="stub"><stopOffset value="2.00"/></edge>
    <edge id="entry_SE_E" from="SE_E_end" to="SE" type="stub"><stopOffset value="2.00"/></edge>
    <edge id="entry_SE_S" from="SE_S_end" to="SE" type="stub"><stopOffset value="2.00"/></edge>
    <edge id="entry_SW_S" from="SW_S_end" to="SW" type="stub"><stopOffset value="2.00"/></edge>
    <edge id="entry_SW_W" from="SW_W_end" to="SW" type="stub"><stopOffset value="2.00"/></edge>
    <edge id="entry_NT_N" from="NT_N_end" to="NT" type="stub"><stopOffset value="2.00"/></edge>
    <edge id="entry_ST_S" from="ST_S_end" to="ST" type="stub"><stopOffset value="2.00"/></edge>
    <!-- exit stubs -->
    <edge id="exit_NW_N" from="NW" to="NW_N_end" type="stub"/>
    <edge id="exit_NW_W" from="NW" to="NW_W_end" type="stub"/>
    <edge id="exit_NE_N" from="NE" to="NE_N_end" type="stub"/>
    <edge id="exit_NE_E" from="NE" to="NE_E_end" type="stub"/>
    <edge id="exit_SE_E" from="SE" to="SE_E_end" type="stub"/>
    <edge id="exit_SE_S" from="SE" to="SE_S_end" type="stub"/>
    <edge id="exit_SW_S" from="SW" to="SW_S_end" type="stub"/>
    <edge id="exit_SW_W" from="SW" to="SW_W_end" type="stub"/>
    <edge id="exit_NT_N" from="NT" to="NT_N_end" type="stub"/>
    <edge id="exit_ST_S" from="ST" to="ST_S_end" type="stub"/>
</edges>
