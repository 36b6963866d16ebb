<?xml version="1.0" encoding="UTF-8"?>
<!-- Demand of the block_mix example (sorted by departure time, as SUMO reads it): ordinary
     cars (no random dawdling or speed factor, so that runs differ by the cars
     alone) driving through the block and one parking the SUMO way; cars of vType "courteous"
     that park (a parkingArea stop ahead: parker_W stays, its trip ends there; parker_E
     leaves again after the stop's duration by the exit its route ends on) or leave a
     space (inserted parked, departPos="stop", leaving at the stop's "until"); and
     two courteous ones the plugin hands back to SUMO (no parking stop; inserted inside
     the block, not at an entry). -->
<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <vType id="courteous" length="5.1" width="2.0" minGap="1.5" maxSpeed="5.0" color="0,0.6,1"/>
    <vType id="car" length="4.5" width="1.8" minGap="2.0" maxSpeed="8.0" accel="2.0" decel="4.5" sigma="0" speedDev="0"/>

    <trip id="leaver_N" type="courteous" depart="0.00" departPos="stop" from="N_in_0" to="exit_NE_E">
        <stop parkingArea="P_N_in_1" until="5"/>
    </trip>
    <trip id="leaver_S" type="courteous" depart="0.00" departPos="stop" from="S_out_0" to="exit_SW_W">
        <stop parkingArea="P_S_out_2" until="20"/>
    </trip>
    <trip id="car_0" type="car" depart="1.00" from="entry_NW_W" to="exit_NE_E" departLane="best" departSpeed="max"/>
    <trip id="parker_W" type="courteous" depart="2.00" from="entry_NW_W" to="N_in_1">
        <stop parkingArea="P_N_in_3" duration="10000"/>
    </trip>
    <trip id="car_park" type="car" depart="4.00" from="entry_ST_S" to="exit_NT_N" departLane="best">
        <stop parkingArea="P_E_out_2" duration="20"/>
    </trip>
    <trip id="car_1" type="car" depart="6.00" from="entry_SE_S" to="exit_NW_N" departLane="best" departSpeed="max"/>
    <trip id="parker_E" type="courteous" depart="8.00" from="entry_SE_E" to="exit_SW_W">
        <stop parkingArea="P_S_in_1" duration="20"/>
    </trip>
    <trip id="car_2" type="car" depart="10.00" from="entry_NE_N" to="exit_SW_S" departLane="best" departSpeed="max"/>
    <trip id="courteous_through" type="courteous" depart="12.00" from="entry_NT_N" to="exit_ST_S"/>
    <trip id="car_3" type="car" depart="15.00" from="entry_SW_W" to="exit_NE_E" departLane="best" departSpeed="max"/>
    <trip id="car_4" type="car" depart="20.00" from="entry_NW_W" to="exit_SE_E" departLane="best" departSpeed="max"/>
    <trip id="courteous_inside" type="courteous" depart="25.00" from="E_in" to="exit_SE_S">
        <stop parkingArea="P_E_in_3" duration="20"/>
    </trip>
</routes>
