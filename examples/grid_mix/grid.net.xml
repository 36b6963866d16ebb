<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-24T02:05:14.801847+00:00 by Eclipse SUMO netgenerate 1.28.0
<netgenerateConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netgenerateConfiguration.xsd">

    <grid_network>
        <grid value="true"/>
        <grid.number value="3"/>
        <grid.length value="120"/>
        <grid.attach-length value="60"/>
    </grid_network>

    <output>
        <output-file value="grid.net.xml"/>
    </output>

    <building_defaults>
        <default.lanenumber value="1"/>
        <default.lanewidth value="3.0"/>
        <default.junctions.radius value="6"/>
        <default.junctions.type value="traffic_light"/>
    </building_defaults>

</netgenerateConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,360.00,360.00" origBoundary="0.00,0.00,360.00,360.00" projParameter="!"/>

    <edge id=":A0_0" function="internal">
        <lane id=":A0_0_0" index="0" speed="7.41" length="12.10" width="3.00" shape="58.50,69.00 58.03,65.72 56.62,63.38 54.28,61.97 51.00,61.50"/>
    </edge>
    <edge id=":A0_1" function="internal">
        <lane id=":A0_1_0" index="0" speed="13.89" length="18.00" width="3.00" shape="58.50,69.00 58.50,51.00"/>
    </edge>
    <edge id=":A0_2" function="internal">
        <lane id=":A0_2_0" index="0" speed="8.68" length="4.31" width="3.00" shape="58.50,69.00 59.11,64.74"/>
    </edge>
    <edge id=":A0_3" function="internal">
        <lane id=":A0_3_0" index="0" speed="3.53" length="1.35" width="3.00" shape="58.50,69.00 59.25,67.88"/>
    </edge>
    <edge id=":A0_16" function="internal">
        <lane id=":A0_16_0" index="0" speed="8.68" length="12.63" width="3.00" shape="59.11,64.74 59.16,64.41 61.12,61.12 64.41,59.16 69.00,58.50"/>
    </edge>
    <edge id=":A0_17" function="internal">
        <lane id=":A0_17_0" index="0" speed="3.53" length="3.03" width="3.00" shape="59.25,67.88 60.00,67.50 60.75,67.88 61.50,69.00"/>
    </edge>
    <edge id=":A0_4" function="internal">
        <lane id=":A0_4_0" index="0" speed="7.41" length="12.10" width="3.00" shape="69.00,61.50 65.72,61.97 63.38,63.38 61.97,65.72 61.50,69.00"/>
    </edge>
    <edge id=":A0_5" function="internal">
        <lane id=":A0_5_0" index="0" speed="13.89" length="18.00" width="3.00" shape="69.00,61.50 51.00,61.50"/>
    </edge>
    <edge id=":A0_6" function="internal">
        <lane id=":A0_6_0" index="0" speed="8.68" length="4.31" width="3.00" shape="69.00,61.50 64.74,60.89"/>
    </edge>
    <edge id=":A0_7" function="internal">
        <lane id=":A0_7_0" index="0" speed="3.53" length="1.35" width="3.00" shape="69.00,61.50 67.88,60.75"/>
    </edge>
    <edge id=":A0_18" function="internal">
        <lane id=":A0_18_0" index="0" speed="8.68" length="12.63" width="3.00" shape="64.74,60.89 64.41,60.84 61.12,58.88 59.16,55.59 58.50,51.00"/>
    </edge>
    <edge id=":A0_19" function="internal">
        <lane id=":A0_19_0" index="0" speed="3.53" length="3.03" width="3.00" shape="67.88,60.75 67.50,60.00 67.88,59.25 69.00,58.50"/>
    </edge>
    <edge id=":A0_8" function="internal">
        <lane id=":A0_8_0" index="0" speed="7.41" length="12.10" width="3.00" shape="61.50,51.00 61.97,54.28 63.38,56.62 65.72,58.03 69.00,58.50"/>
    </edge>
    <edge id=":A0_9" function="internal">
        <lane id=":A0_9_0" index="0" speed="13.89" length="18.00" width="3.00" shape="61.50,51.00 61.50,69.00"/>
    </edge>
    <edge id=":A0_10" function="internal">
        <lane id=":A0_10_0" index="0" speed="8.68" length="4.31" width="3.00" shape="61.50,51.00 60.89,55.26"/>
    </edge>
    <edge id=":A0_11" function="internal">
        <lane id=":A0_11_0" index="0" speed="3.53" length="1.35" width="3.00" shape="61.50,51.00 60.75,52.12"/>
    </edge>
    <edge id=":A0_20" function="internal">
        <lane id=":A0_20_0" index="0" speed="8.68" length="12.63" width="3.00" shape="60.89,55.26 60.84,55.59 58.88,58.88 55.59,60.84 51.00,61.50"/>
    </edge>
    <edge id=":A0_21" function="internal">
        <lane id=":A0_21_0" index="0" speed="3.53" length="3.03" width="3.00" shape="60.75,52.12 60.00,52.50 59.25,52.12 58.50,51.00"/>
    </edge>
    <edge id=":A0_12" function="internal">
        <lane id=":A0_12_0" index="0" speed="7.41" length="12.10" width="3.00" shape="51.00,58.50 54.28,58.03 56.62,56.62 58.03,54.28 58.50,51.00"/>
    </edge>
    <edge id=":A0_13" function="internal">
        <lane id=":A0_13_0" index="0" speed="13.89" length="18.00" width="3.00" shape="51.00,58.50 69.00,58.50"/>
    </edge>
    <edge id=":A0_14" function="internal">
        <lane id=":A0_14_0" index="0" speed="8.68" length="4.31" width="3.00" shape="51.00,58.50 55.26,59.11"/>
    </edge>
    <edge id=":A0_15" function="internal">
        <lane id=":A0_15_0" index="0" speed="3.53" length="1.35" width="3.00" shape="51.00,58.50 52.12,59.25"/>
    </edge>
    <edge id=":A0_22" function="internal">
        <lane id=":A0_22_0" index="0" speed="8.68" length="12.63" width="3.00" shape="55.26,59.11 55.59,59.16 58.88,61.12 60.84,64.41 61.50,69.00"/>
    </edge>
    <edge id=":A0_23" function="internal">
        <lane id=":A0_23_0" index="0" speed="3.53" length="3.03" width="3.00" shape="52.12,59.25 52.50,60.00 52.12,60.75 51.00,61.50"/>
    </edge>
    <edge id=":A1_0" function="internal">
        <lane id=":A1_0_0" index="0" speed="7.41" length="12.10" width="3.00" shape="58.50,189.00 58.03,185.72 56.62,183.38 54.28,181.97 51.00,181.50"/>
    </edge>
    <edge id=":A1_1" function="internal">
        <lane id=":A1_1_0" index="0" speed="13.89" length="18.00" width="3.00" shape="58.50,189.00 58.50,171.00"/>
    </edge>
    <edge id=":A1_2" function="internal">
        <lane id=":A1_2_0" index="0" speed="8.68" length="4.31" width="3.00" shape="58.50,189.00 59.11,184.74"/>
    </edge>
    <edge id=":A1_3" function="internal">
        <lane id=":A1_3_0" index="0" speed="3.53" length="1.35" width="3.00" shape="58.50,189.00 59.25,187.88"/>
    </edge>
    <edge id=":A1_16" function="internal">
        <lane id=":A1_16_0" index="0" speed="8.68" length="12.63" width="3.00" shape="59.11,184.74 59.16,184.41 61.12,181.12 64.41,179.16 69.00,178.50"/>
    </edge>
    <edge id=":A1_17" function="internal">
        <lane id=":A1_17_0" index="0" speed="3.53" length="3.03" width="3.00" shape="59.25,187.88 60.00,187.50 60.75,187.88 61.50,189.00"/>
    </edge>
    <edge id=":A1_4" function="internal">
        <lane id=":A1_4_0" index="0" speed="7.41" length="12.10" width="3.00" shape="69.00,181.50 65.72,181.97 63.38,183.38 61.97,185.72 61.50,189.00"/>
    </edge>
    <edge id=":A1_5" function="internal">
        <lane id=":A1_5_0" index="0" speed="13.89" length="18.00" width="3.00" shape="69.00,181.50 51.00,181.50"/>
    </edge>
    <edge id=":A1_6" function="internal">
        <lane id=":A1_6_0" index="0" speed="8.68" length="4.31" width="3.00" shape="69.00,181.50 64.74,180.89"/>
    </edge>
    <edge id=":A1_7" function="internal">
        <lane id=":A1_7_0" index="0" speed="3.53" length="1.35" width="3.00" shape="69.00,181.50 67.88,180.75"/>
    </edge>
    <edge id=":A1_18" function="internal">
        <lane id=":A1_18_0" index="0" speed="8.68" length="12.63" width="3.00" shape="64.74,180.89 64.41,180.84 61.12,178.88 59.16,175.59 58.50,171.00"/>
    </edge>
    <edge id=":A1_19" function="internal">
        <lane id=":A1_19_0" index="0" speed="3.53" length="3.03" width="3.00" shape="67.88,180.75 67.50,180.00 67.88,179.25 69.00,178.50"/>
    </edge>
    <edge id=":A1_8" function="internal">
        <lane id=":A1_8_0" index="0" speed="7.41" length="12.10" width="3.00" shape="61.50,171.00 61.97,174.28 63.38,176.62 65.72,178.03 69.00,178.50"/>
    </edge>
    <edge id=":A1_9" function="internal">
        <lane id=":A1_9_0" index="0" speed="13.89" length="18.00" width="3.00" shape="61.50,171.00 61.50,189.00"/>
    </edge>
    <edge id=":A1_10" function="internal">
        <lane id=":A1_10_0" index="0" speed="8.68" length="4.31" width="3.00" shape="61.50,171.00 60.89,175.26"/>
    </edge>
    <edge id=":A1_11" function="internal">
        <lane id=":A1_11_0" index="0" speed="3.53" length="1.35" width="3.00" shape="61.50,171.00 60.75,172.12"/>
    </edge>
    <edge id=":A1_20" function="internal">
        <lane id=":A1_20_0" index="0" speed="8.68" length="12.63" width="3.00" shape="60.89,175.26 60.84,175.59 58.88,178.88 55.59,180.84 51.00,181.50"/>
    </edge>
    <edge id=":A1_21" function="internal">
        <lane id=":A1_21_0" index="0" speed="3.53" length="3.03" width="3.00" shape="60.75,172.12 60.00,172.50 59.25,172.12 58.50,171.00"/>
    </edge>
    <edge id=":A1_12" function="internal">
        <lane id=":A1_12_0" index="0" speed="7.41" length="12.10" width="3.00" shape="51.00,178.50 54.28,178.03 56.62,176.62 58.03,174.28 58.50,171.00"/>
    </edge>
    <edge id=":A1_13" function="internal">
        <lane id=":A1_13_0" index="0" speed="13.89" length="18.00" width="3.00" shape="51.00,178.50 69.00,178.50"/>
    </edge>
    <edge id=":A1_14" function="internal">
        <lane id=":A1_14_0" index="0" speed="8.68" length="4.31" width="3.00" shape="51.00,178.50 55.26,179.11"/>
    </edge>
    <edge id=":A1_15" function="internal">
        <lane id=":A1_15_0" index="0" speed="3.53" length="1.35" width="3.00" shape="51.00,178.50 52.12,179.25"/>
    </edge>
    <edge id=":A1_22" function="internal">
        <lane id=":A1_22_0" index="0" speed="8.68" length="12.63" width="3.00" shape="55.26,179.11 55.59,179.16 58.88,181.12 60.84,184.41 61.50,189.00"/>
    </edge>
    <edge id=":A1_23" function="internal">
        <lane id=":A1_23_0" index="0" speed="3.53" length="3.03" width="3.00" shape="52.12,179.25 52.50,180.00 52.12,180.75 51.00,181.50"/>
    </edge>
    <edge id=":A2_0" function="internal">
        <lane id=":A2_0_0" index="0" speed="7.41" length="12.10" width="3.00" shape="58.50,309.00 58.03,305.72 56.62,303.38 54.28,301.97 51.00,301.50"/>
    </edge>
    <edge id=":A2_1" function="internal">
        <lane id=":A2_1_0" index="0" speed="13.89" length="18.00" width="3.00" shape="58.50,309.00 58.50,291.00"/>
    </edge>
    <edge id=":A2_2" function="internal">
        <lane id=":A2_2_0" index="0" speed="8.68" length="4.31" width="3.00" shape="58.50,309.00 59.11,304.74"/>
    </edge>
    <edge id=":A2_3" function="internal">
        <lane id=":A2_3_0" index="0" speed="3.53" length="1.35" width="3.00" shape="58.50,309.00 59.25,307.88"/>
    </edge>
    <edge id=":A2_16" function="internal">
        <lane id=":A2_16_0" index="0" speed="8.68" length="12.63" width="3.00" shape="59.11,304.74 59.16,304.41 61.12,301.12 64.41,299.16 69.00,298.50"/>
    </edge>
    <edge id=":A2_17" function="internal">
        <lane id=":A2_17_0" index="0" speed="3.53" length="3.03" width="3.00" shape="59.25,307.88 60.00,307.50 60.75,307.88 61.50,309.00"/>
    </edge>
    <edge id=":A2_4" function="internal">
        <lane id=":A2_4_0" index="0" speed="7.41" length="12.10" width="3.00" shape="69.00,301.50 65.72,301.97 63.38,303.38 61.97,305.72 61.50,309.00"/>
    </edge>
    <edge id=":A2_5" function="internal">
        <lane id=":A2_5_0" index="0" speed="13.89" length="18.00" width="3.00" shape="69.00,301.50 51.00,301.50"/>
    </edge>
    <edge id=":A2_6" function="internal">
        <lane id=":A2_6_0" index="0" speed="8.68" length="4.31" width="3.00" shape="69.00,301.50 64.74,300.89"/>
    </edge>
    <edge id=":A2_7" function="internal">
        <lane id=":A2_7_0" index="0" speed="3.53" length="1.35" width="3.00" shape="69.00,301.50 67.88,300.75"/>
    </edge>
    <edge id=":A2_18" function="internal">
        <lane id=":A2_18_0" index="0" speed="8.68" length="12.63" width="3.00" shape="64.74,300.89 64.41,300.84 61.12,298.88 59.16,295.59 58.50,291.00"/>
    </edge>
    <edge id=":A2_19" function="internal">
        <lane id=":A2_19_0" index="0" speed="3.53" length="3.03" width="3.00" shape="67.88,300.75 67.50,300.00 67.88,299.25 69.00,298.50"/>
    </edge>
    <edge id=":A2_8" function="internal">
        <lane id=":A2_8_0" index="0" speed="7.41" length="12.10" width="3.00" shape="61.50,291.00 61.97,294.28 63.38,296.62 65.72,298.03 69.00,298.50"/>
    </edge>
    <edge id=":A2_9" function="internal">
        <lane id=":A2_9_0" index="0" speed="13.89" length="18.00" width="3.00" shape="61.50,291.00 61.50,309.00"/>
    </edge>
    <edge id=":A2_10" function="internal">
        <lane id=":A2_10_0" index="0" speed="8.68" length="4.31" width="3.00" shape="61.50,291.00 60.89,295.26"/>
    </edge>
    <edge id=":A2_11" function="internal">
        <lane id=":A2_11_0" index="0" speed="3.53" length="1.35" width="3.00" shape="61.50,291.00 60.75,292.12"/>
    </edge>
    <edge id=":A2_20" function="internal">
        <lane id=":A2_20_0" index="0" speed="8.68" length="12.63" width="3.00" shape="60.89,295.26 60.84,295.59 58.88,298.88 55.59,300.84 51.00,301.50"/>
    </edge>
    <edge id=":A2_21" function="internal">
        <lane id=":A2_21_0" index="0" speed="3.53" length="3.03" width="3.00" shape="60.75,292.12 60.00,292.50 59.25,292.12 58.50,291.00"/>
    </edge>
    <edge id=":A2_12" function="internal">
        <lane id=":A2_12_0" index="0" speed="7.41" length="12.10" width="3.00" shape="51.00,298.50 54.28,298.03 56.62,296.62 58.03,294.28 58.50,291.00"/>
    </edge>
    <edge id=":A2_13" function="internal">
        <lane id=":A2_13_0" index="0" speed="13.89" length="18.00" width="3.00" shape="51.00,298.50 69.00,298.50"/>
    </edge>
    <edge id=":A2_14" function="internal">
        <lane id=":A2_14_0" index="0" speed="8.68" length="4.31" width="3.00" shape="51.00,298.50 55.26,299.11"/>
    </edge>
    <edge id=":A2_15" function="internal">
        <lane id=":A2_15_0" index="0" speed="3.53" length="1.35" width="3.00" shape="51.00,298.50 52.12,299.25"/>
    </edge>
    <edge id=":A2_22" function="internal">
        <lane id=":A2_22_0" index="0" speed="8.68" length="12.63" width="3.00" shape="55.26,299.11 55.59,299.16 58.88,301.12 60.84,304.41 61.50,309.00"/>
    </edge>
    <edge id=":A2_23" function="internal">
        <lane id=":A2_23_0" index="0" speed="3.53" length="3.03" width="3.00" shape="52.12,299.25 52.50,300.00 52.12,300.75 51.00,301.50"/>
    </edge>
    <edge id=":B0_0" function="internal">
        <lane id=":B0_0_0" index="0" speed="7.41" length="12.10" width="3.00" shape="178.50,69.00 178.03,65.72 176.62,63.38 174.28,61.97 171.00,61.50"/>
    </edge>
    <edge id=":B0_1" function="internal">
        <lane id=":B0_1_0" index="0" speed="13.89" length="18.00" width="3.00" shape="178.50,69.00 178.50,51.00"/>
    </edge>
    <edge id=":B0_2" function="internal">
        <lane id=":B0_2_0" index="0" speed="8.68" length="4.31" width="3.00" shape="178.50,69.00 179.11,64.74"/>
    </edge>
    <edge id=":B0_3" function="internal">
        <lane id=":B0_3_0" index="0" speed="3.53" length="1.35" width="3.00" shape="178.50,69.00 179.25,67.88"/>
    </edge>
    <edge id=":B0_16" function="internal">
        <lane id=":B0_16_0" index="0" speed="8.68" length="12.63" width="3.00" shape="179.11,64.74 179.16,64.41 181.12,61.12 184.41,59.16 189.00,58.50"/>
    </edge>
    <edge id=":B0_17" function="internal">
        <lane id=":B0_17_0" index="0" speed="3.53" length="3.03" width="3.00" shape="179.25,67.88 180.00,67.50 180.75,67.88 181.50,69.00"/>
    </edge>
    <edge id=":B0_4" function="internal">
        <lane id=":B0_4_0" index="0" speed="7.41" length="12.10" width="3.00" shape="189.00,61.50 185.72,61.97 183.38,63.38 181.97,65.72 181.50,69.00"/>
    </edge>
    <edge id=":B0_5" function="internal">
        <lane id=":B0_5_0" index="0" speed="13.89" length="18.00" width="3.00" shape="189.00,61.50 171.00,61.50"/>
    </edge>
    <edge id=":B0_6" function="internal">
        <lane id=":B0_6_0" index="0" speed="8.68" length="4.31" width="3.00" shape="189.00,61.50 184.74,60.89"/>
    </edge>
    <edge id=":B0_7" function="internal">
        <lane id=":B0_7_0" index="0" speed="3.53" length="1.35" width="3.00" shape="189.00,61.50 187.88,60.75"/>
    </edge>
    <edge id=":B0_18" function="internal">
        <lane id=":B0_18_0" index="0" speed="8.68" length="12.63" width="3.00" shape="184.74,60.89 184.41,60.84 181.12,58.88 179.16,55.59 178.50,51.00"/>
    </edge>
    <edge id=":B0_19" function="internal">
        <lane id=":B0_19_0" index="0" speed="3.53" length="3.03" width="3.00" shape="187.88,60.75 187.50,60.00 187.88,59.25 189.00,58.50"/>
    </edge>
    <edge id=":B0_8" function="internal">
        <lane id=":B0_8_0" index="0" speed="7.41" length="12.10" width="3.00" shape="181.50,51.00 181.97,54.28 183.38,56.62 185.72,58.03 189.00,58.50"/>
    </edge>
    <edge id=":B0_9" function="internal">
        <lane id=":B0_9_0" index="0" speed="13.89" length="18.00" width="3.00" shape="181.50,51.00 181.50,69.00"/>
    </edge>
    <edge id=":B0_10" function="internal">
        <lane id=":B0_10_0" index="0" speed="8.68" length="4.31" width="3.00" shape="181.50,51.00 180.89,55.26"/>
    </edge>
    <edge id=":B0_11" function="internal">
        <lane id=":B0_11_0" index="0" speed="3.53" length="1.35" width="3.00" shape="181.50,51.00 180.75,52.12"/>
    </edge>
    <edge id=":B0_20" function="internal">
        <lane id=":B0_20_0" index="0" speed="8.68" length="12.63" width="3.00" shape="180.89,55.26 180.84,55.59 178.88,58.88 175.59,60.84 171.00,61.50"/>
    </edge>
    <edge id=":B0_21" function="internal">
        <lane id=":B0_21_0" index="0" speed="3.53" length="3.03" width="3.00" shape="180.75,52.12 180.00,52.50 179.25,52.12 178.50,51.00"/>
    </edge>
    <edge id=":B0_12" function="internal">
        <lane id=":B0_12_0" index="0" speed="7.41" length="12.10" width="3.00" shape="171.00,58.50 174.28,58.03 176.62,56.62 178.03,54.28 178.50,51.00"/>
    </edge>
    <edge id=":B0_13" function="internal">
        <lane id=":B0_13_0" index="0" speed="13.89" length="18.00" width="3.00" shape="171.00,58.50 189.00,58.50"/>
    </edge>
    <edge id=":B0_14" function="internal">
        <lane id=":B0_14_0" index="0" speed="8.68" length="4.31" width="3.00" shape="171.00,58.50 175.26,59.11"/>
    </edge>
    <edge id=":B0_15" function="internal">
        <lane id=":B0_15_0" index="0" speed="3.53" length="1.35" width="3.00" shape="171.00,58.50 172.12,59.25"/>
    </edge>
    <edge id=":B0_22" function="internal">
        <lane id=":B0_22_0" index="0" speed="8.68" length="12.63" width="3.00" shape="175.26,59.11 175.59,59.16 178.88,61.12 180.84,64.41 181.50,69.00"/>
    </edge>
    <edge id=":B0_23" function="internal">
        <lane id=":B0_23_0" index="0" speed="3.53" length="3.03" width="3.00" shape="172.12,59.25 172.50,60.00 172.12,60.75 171.00,61.50"/>
    </edge>
    <edge id=":B1_0" function="internal">
        <lane id=":B1_0_0" index="0" speed="7.41" length="12.10" width="3.00" shape="178.50,189.00 178.03,185.72 176.62,183.38 174.28,181.97 171.00,181.50"/>
    </edge>
    <edge id=":B1_1" function="internal">
        <lane id=":B1_1_0" index="0" speed="13.89" length="18.00" width="3.00" shape="178.50,189.00 178.50,171.00"/>
    </edge>
    <edge id=":B1_2" function="internal">
        <lane id=":B1_2_0" index="0" speed="8.68" length="4.31" width="3.00" shape="178.50,189.00 179.11,184.74"/>
    </edge>
    <edge id=":B1_3" function="internal">
        <lane id=":B1_3_0" index="0" speed="3.53" length="1.35" width="3.00" shape="178.50,189.00 179.25,187.88"/>
    </edge>
    <edge id=":B1_16" function="internal">
        <lane id=":B1_16_0" index="0" speed="8.68" length="12.63" width="3.00" shape="179.11,184.74 179.16,184.41 181.12,181.12 184.41,179.16 189.00,178.50"/>
    </edge>
    <edge id=":B1_17" function="internal">
        <lane id=":B1_17_0" index="0" speed="3.53" length="3.03" width="3.00" shape="179.25,187.88 180.00,187.50 180.75,187.88 181.50,189.00"/>
    </edge>
    <edge id=":B1_4" function="internal">
        <lane id=":B1_4_0" index="0" speed="7.41" length="12.10" width="3.00" shape="189.00,181.50 185.72,181.97 183.38,183.38 181.97,185.72 181.50,189.00"/>
    </edge>
    <edge id=":B1_5" function="internal">
        <lane id=":B1_5_0" index="0" speed="13.89" length="18.00" width="3.00" shape="189.00,181.50 171.00,181.50"/>
    </edge>
    <edge id=":B1_6" function="internal">
        <lane id=":B1_6_0" index="0" speed="8.68" length="4.31" width="3.00" shape="189.00,181.50 184.74,180.89"/>
    </edge>
    <edge id=":B1_7" function="internal">
        <lane id=":B1_7_0" index="0" speed="3.53" length="1.35" width="3.00" shape="189.00,181.50 187.88,180.75"/>
    </edge>
    <edge id=":B1_18" function="internal">
        <lane id=":B1_18_0" index="0" speed="8.68" length="12.63" width="3.00" shape="184.74,180.89 184.41,180.84 181.12,178.88 179.16,175.59 178.50,171.00"/>
    </edge>
    <edge id=":B1_19" function="internal">
        <lane id=":B1_19_0" index="0" speed="3.53" length="3.03" width="3.00" shape="187.88,180.75 187.50,180.00 187.88,179.25 189.00,178.50"/>
    </edge>
    <edge id=":B1_8" function="internal">
        <lane id=":B1_8_0" index="0" speed="7.41" length="12.10" width="3.00" shape="181.50,171.00 181.97,174.28 183.38,176.62 185.72,178.03 189.00,178.50"/>
    </edge>
    <edge id=":B1_9" function="internal">
        <lane id=":B1_9_0" index="0" speed="13.89" length="18.00" width="3.00" shape="181.50,171.00 181.50,189.00"/>
    </edge>
    <edge id=":B1_10" function="internal">
        <lane id=":B1_10_0" index="0" speed="8.68" length="4.31" width="3.00" shape="181.50,171.00 180.89,175.26"/>
    </edge>
    <edge id=":B1_11" function="internal">
        <lane id=":B1_11_0" index="0" speed="3.53" length="1.35" width="3.00" shape="181.50,171.00 180.75,172.12"/>
    </edge>
    <edge id=":B1_20" function="internal">
        <lane id=":B1_20_0" index="0" speed="8.68" length="12.63" width="3.00" shape="180.89,175.26 180.84,175.59 178.88,178.88 175.59,180.84 171.00,181.50"/>
    </edge>
    <edge id=":B1_21" function="internal">
        <lane id=":B1_21_0" index="0" speed="3.53" length="3.03" width="3.00" shape="180.75,172.12 180.00,172.50 179.25,172.12 178.50,171.00"/>
    </edge>
    <edge id=":B1_12" function="internal">
        <lane id=":B1_12_0" index="0" speed="7.41" length="12.10" width="3.00" shape="171.00,178.50 174.28,178.03 176.62,176.62 178.03,174.28 178.50,171.00"/>
    </edge>
    <edge id=":B1_13" function="internal">
        <lane id=":B1_13_0" index="0" speed="13.89" length="18.00" width="3.00" shape="171.00,178.50 189.00,178.50"/>
    </edge>
    <edge id=":B1_14" function="internal">
        <lane id=":B1_14_0" index="0" speed="8.68" length="4.31" width="3.00" shape="171.00,178.50 175.26,179.11"/>
    </edge>
    <edge id=":B1_15" function="internal">
        <lane id=":B1_15_0" index="0" speed="3.53" length="1.35" width="3.00" shape="171.00,178.50 172.12,179.25"/>
    </edge>
    <edge id=":B1_22" function="internal">
        <lane id=":B1_22_0" index="0" speed="8.68" length="12.63" width="3.00" shape="175.26,179.11 175.59,179.16 178.88,181.12 180.84,184.41 181.50,189.00"/>
    </edge>
    <edge id=":B1_23" function="internal">
        <lane id=":B1_23_0" index="0" speed="3.53" length="3.03" width="3.00" shape="172.12,179.25 172.50,180.00 172.12,180.75 171.00,181.50"/>
    </edge>
    <edge id=":B2_0" function="internal">
        <lane id=":B2_0_0" index="0" speed="7.41" length="12.10" width="3.00" shape="178.50,309.00 178.03,305.72 176.62,303.38 174.28,301.97 171.00,301.50"/>
    </edge>
    <edge id=":B2_1" function="internal">
        <lane id=":B2_1_0" index="0" speed="13.89" length="18.00" width="3.00" shape="178.50,309.00 178.50,291.00"/>
    </edge>
    <edge id=":B2_2" function="internal">
        <lane id=":B2_2_0" index="0" speed="8.68" length="4.31" width="3.00" shape="178.50,309.00 179.11,304.74"/>
    </edge>
    <edge id=":B2_3" function="internal">
        <lane id=":B2_3_0" index="0" speed="3.53" length="1.35" width="3.00" shape="178.50,309.00 179.25,307.88"/>
    </edge>
    <edge id=":B2_16" function="internal">
        <lane id=":B2_16_0" index="0" speed="8.68" length="12.63" width="3.00" shape="179.11,304.74 179.16,304.41 181.12,301.12 184.41,299.16 189.00,298.50"/>
    </edge>
    <edge id=":B2_17" function="internal">
        <lane id=":B2_17_0" index="0" speed="3.53" length="3.03" width="3.00" shape="179.25,307.88 180.00,307.50 180.75,307.88 181.50,309.00"/>
    </edge>
    <edge id=":B2_4" function="internal">
        <lane id=":B2_4_0" index="0" speed="7.41" length="12.10" width="3.00" shape="189.00,301.50 185.72,301.97 183.38,303.38 181.97,305.72 181.50,309.00"/>
    </edge>
    <edge id=":B2_5" function="internal">
        <lane id=":B2_5_0" index="0" speed="13.89" length="18.00" width="3.00" shape="189.00,301.50 171.00,301.50"/>
    </edge>
    <edge id=":B2_6" function="internal">
        <lane id=":B2_6_0" index="0" speed="8.68" length="4.31" width="3.00" shape="189.00,301.50 184.74,300.89"/>
    </edge>
    <edge id=":B2_7" function="internal">
        <lane id=":B2_7_0" index="0" speed="3.53" length="1.35" width="3.00" shape="189.00,301.50 187.88,300.75"/>
    </edge>
    <edge id=":B2_18" function="internal">
        <lane id=":B2_18_0" index="0" speed="8.68" length="12.63" width="3.00" shape="184.74,300.89 184.41,300.84 181.12,298.88 179.16,295.59 178.50,291.00"/>
    </edge>
    <edge id=":B2_19" function="internal">
        <lane id=":B2_19_0" index="0" speed="3.53" length="3.03" width="3.00" shape="187.88,300.75 187.50,300.00 187.88,299.25 189.00,298.50"/>
    </edge>
    <edge id=":B2_8" function="internal">
        <lane id=":B2_8_0" index="0" speed="7.41" length="12.10" width="3.00" shape="181.50,291.00 181.97,294.28 183.38,296.62 185.72,298.03 189.00,298.50"/>
    </edge>
    <edge id=":B2_9" function="internal">
        <lane id=":B2_9_0" index="0" speed="13.89" length="18.00" width="3.00" shape="181.50,291.00 181.50,309.00"/>
    </edge>
    <edge id=":B2_10" function="internal">
        <lane id=":B2_10_0" index="0" speed="8.68" length="4.31" width="3.00" shape="181.50,291.00 180.89,295.26"/>
    </edge>
    <edge id=":B2_11" function="internal">
        <lane id=":B2_11_0" index="0" speed="3.53" length="1.35" width="3.00" shape="181.50,291.00 180.75,292.12"/>
    </edge>
    <edge id=":B2_20" function="internal">
        <lane id=":B2_20_0" index="0" speed="8.68" length="12.63" width="3.00" shape="180.89,295.26 180.84,295.59 178.88,298.88 175.59,300.84 171.00,301.50"/>
    </edge>
    <edge id=":B2_21" function="internal">
        <lane id=":B2_21_0" index="0" speed="3.53" length="3.03" width="3.00" shape="180.75,292.12 180.00,292.50 179.25,292.12 178.50,291.00"/>
    </edge>
    <edge id=":B2_12" function="internal">
        <lane id=":B2_12_0" index="0" speed="7.41" length="12.10" width="3.00" shape="171.00,298.50 174.28,298.03 176.62,296.62 178.03,294.28 178.50,291.00"/>
    </edge>
    <edge id=":B2_13" function="internal">
        <lane id=":B2_13_0" index="0" speed="13.89" length="18.00" width="3.00" shape="171.00,298.50 189.00,298.50"/>
    </edge>
    <edge id=":B2_14" function="internal">
        <lane id=":B2_14_0" index="0" speed="8.68" length="4.31" width="3.00" shape="171.00,298.50 175.26,299.11"/>
    </edge>
    <edge id=":B2_15" function="internal">
        <lane id=":B2_15_0" index="0" speed="3.53" length="1.35" width="3.00" shape="171.00,298.50 172.12,299.25"/>
    </edge>
    <edge id=":B2_22" function="internal">
        <lane id=":B2_22_0" index="0" speed="8.68" length="12.63" width="3.00" shape="175.26,299.11 175.59,299.16 178.88,301.12 180.84,304.41 181.50,309.00"/>
    </edge>
    <edge id=":B2_23" function="internal">
        <lane id=":B2_23_0" index="0" speed="3.53" length="3.03" width="3.00" shape="172.12,299.25 172.50,300.00 172.12,300.75 171.00,301.50"/>
    </edge>
    <edge id=":C0_0" function="internal">
        <lane id=":C0_0_0" index="0" speed="7.41" length="12.10" width="3.00" shape="298.50,69.00 298.03,65.72 296.62,63.38 294.28,61.97 291.00,61.50"/>
    </edge>
    <edge id=":C0_1" function="internal">
        <lane id=":C0_1_0" index="0" speed="13.89" length="18.00" width="3.00" shape="298.50,69.00 298.50,51.00"/>
    </edge>
    <edge id=":C0_2" function="internal">
        <lane id=":C0_2_0" index="0" speed="8.68" length="4.31" width="3.00" shape="298.50,69.00 299.11,64.74"/>
    </edge>
    <edge id=":C0_3" function="internal">
        <lane id=":C0_3_0" index="0" speed="3.53" length="1.35" width="3.00" shape="298.50,69.00 299.25,67.88"/>
    </edge>
    <edge id=":C0_16" function="internal">
        <lane id=":C0_16_0" index="0" speed="8.68" length="12.63" width="3.00" shape="299.11,64.74 299.16,64.41 301.12,61.12 304.41,59.16 309.00,58.50"/>
    </edge>
    <edge id=":C0_17" function="internal">
        <lane id=":C0_17_0" index="0" speed="3.53" length="3.03" width="3.00" shape="299.25,67.88 300.00,67.50 300.75,67.88 301.50,69.00"/>
    </edge>
    <edge id=":C0_4" function="internal">
        <lane id=":C0_4_0" index="0" speed="7.41" length="12.10" width="3.00" shape="309.00,61.50 305.72,61.97 303.38,63.38 301.97,65.72 301.50,69.00"/>
    </edge>
    <edge id=":C0_5" function="internal">
        <lane id=":C0_5_0" index="0" speed="13.89" length="18.00" width="3.00" shape="309.00,61.50 291.00,61.50"/>
    </edge>
    <edge id=":C0_6" function="internal">
        <lane id=":C0_6_0" index="0" speed="8.68" length="4.31" width="3.00" shape="309.00,61.50 304.74,60.89"/>
    </edge>
    <edge id=":C0_7" function="internal">
        <lane id=":C0_7_0" index="0" speed="3.53" length="1.35" width="3.00" shape="309.00,61.50 307.88,60.75"/>
    </edge>
    <edge id=":C0_18" function="internal">
        <lane id=":C0_18_0" index="0" speed="8.68" length="12.63" width="3.00" shape="304.74,60.89 304.41,60.84 301.12,58.88 299.16,55.59 298.50,51.00"/>
    </edge>
    <edge id=":C0_19" function="internal">
        <lane id=":C0_19_0" index="0" speed="3.53" length="3.03" width="3.00" shape="307.88,60.75 307.50,60.00 307.88,59.25 309.00,58.50"/>
    </edge>
    <edge id=":C0_8" function="internal">
        <lane id=":C0_8_0" index="0" speed="7.41" length="12.10" width="3.00" shape="301.50,51.00 301.97,54.28 303.38,56.62 305.72,58.03 309.00,58.50"/>
    </edge>
    <edge id=":C0_9" function="internal">
        <lane id=":C0_9_0" index="0" speed="13.89" length="18.00" width="3.00" shape="301.50,51.00 301.50,69.00"/>
    </edge>
    <edge id=":C0_10" function="internal">
        <lane id=":C0_10_0" index="0" speed="8.68" length="4.31" width="3.00" shape="301.50,51.00 300.89,55.26"/>
    </edge>
    <edge id=":C0_11" function="internal">
        <lane id=":C0_11_0" index="0" speed="3.53" length="1.35" width="3.00" shape="301.50,51.00 300.75,52.12"/>
    </edge>
    <edge id=":C0_20" function="internal">
        <lane id=":C0_20_0" index="0" speed="8.68" length="12.63" width="3.00" shape="300.89,55.26 300.84,55.59 298.88,58.88 295.59,60.84 291.00,61.50"/>
    </edge>
    <edge id=":C0_21" function="internal">
        <lane id=":C0_21_0" index="0" speed="3.53" length="3.03" width="3.00" shape="300.75,52.12 300.00,52.50 299.25,52.12 298.50,51.00"/>
    </edge>
    <edge id=":C0_12" function="internal">
        <lane id=":C0_12_0" index="0" speed="7.41" length="12.10" width="3.00" shape="291.00,58.50 294.28,58.03 296.62,56.62 298.03,54.28 298.50,51.00"/>
    </edge>
    <edge id=":C0_13" function="internal">
        <lane id=":C0_13_0" index="0" speed="13.89" length="18.00" width="3.00" shape="291.00,58.50 309.00,58.50"/>
    </edge>
    <edge id=":C0_14" function="internal">
        <lane id=":C0_14_0" index="0" speed="8.68" length="4.31" width="3.00" shape="291.00,58.50 295.26,59.11"/>
    </edge>
    <edge id=":C0_15" function="internal">
        <lane id=":C0_15_0" index="0" speed="3.53" length="1.35" width="3.00" shape="291.00,58.50 292.12,59.25"/>
    </edge>
    <edge id=":C0_22" function="internal">
        <lane id=":C0_22_0" index="0" speed="8.68" length="12.63" width="3.00" shape="295.26,59.11 295.59,59.16 298.88,61.12 300.84,64.41 301.50,69.00"/>
    </edge>
    <edge id=":C0_23" function="internal">
        <lane id=":C0_23_0" index="0" speed="3.53" length="3.03" width="3.00" shape="292.12,59.25 292.50,60.00 292.12,60.75 291.00,61.50"/>
    </edge>
    <edge id=":C1_0" function="internal">
        <lane id=":C1_0_0" index="0" speed="7.41" length="12.10" width="3.00" shape="298.50,189.00 298.03,185.72 296.62,183.38 294.28,181.97 291.00,181.50"/>
    </edge>
    <edge id=":C1_1" function="internal">
        <lane id=":C1_1_0" index="0" speed="13.89" length="18.00" width="3.00" shape="298.50,189.00 298.50,171.00"/>
    </edge>
    <edge id=":C1_2" function="internal">
        <lane id=":C1_2_0" index="0" speed="8.68" length="4.31" width="3.00" shape="298.50,189.00 299.11,184.74"/>
    </edge>
    <edge id=":C1_3" function="internal">
        <lane id=":C1_3_0" index="0" speed="3.53" length="1.35" width="3.00" shape="298.50,189.00 299.25,187.88"/>
    </edge>
    <edge id=":C1_16" function="internal">
        <lane id=":C1_16_0" index="0" speed="8.68" length="12.63" width="3.00" shape="299.11,184.74 299.16,184.41 301.12,181.12 304.41,179.16 309.00,178.50"/>
    </edge>
    <edge id=":C1_17" function="internal">
        <lane id=":C1_17_0" index="0" speed="3.53" length="3.03" width="3.00" shape="299.25,187.88 300.00,187.50 300.75,187.88 301.50,189.00"/>
    </edge>
    <edge id=":C1_4" function="internal">
        <lane id=":C1_4_0" index="0" speed="7.41" length="12.10" width="3.00" shape="309.00,181.50 305.72,181.97 303.38,183.38 301.97,185.72 301.50,189.00"/>
    </edge>
    <edge id=":C1_5" function="internal">
        <lane id=":C1_5_0" index="0" speed="13.89" length="18.00" width="3.00" shape="309.00,181.50 291.00,181.50"/>
    </edge>
    <edge id=":C1_6" function="internal">
        <lane id=":C1_6_0" index="0" speed="8.68" length="4.31" width="3.00" shape="309.00,181.50 304.74,180.89"/>
    </edge>
    <edge id=":C1_7" function="internal">
        <lane id=":C1_7_0" index="0" speed="3.53" length="1.35" width="3.00" shape="309.00,181.50 307.88,180.75"/>
    </edge>
    <edge id=":C1_18" function="internal">
        <lane id=":C1_18_0" index="0" speed="8.68" length="12.63" width="3.00" shape="304.74,180.89 304.41,180.84 301.12,178.88 299.16,175.59 298.50,171.00"/>
    </edge>
    <edge id=":C1_19" function="internal">
        <lane id=":C1_19_0" index="0" speed="3.53" length="3.03" width="3.00" shape="307.88,180.75 307.50,180.00 307.88,179.25 309.00,178.50"/>
    </edge>
    <edge id=":C1_8" function="internal">
        <lane id=":C1_8_0" index="0" speed="7.41" length="12.10" width="3.00" shape="301.50,171.00 301.97,174.28 303.38,176.62 305.72,178.03 309.00,178.50"/>
    </edge>
    <edge id=":C1_9" function="internal">
        <lane id=":C1_9_0" index="0" speed="13.89" length="18.00" width="3.00" shape="301.50,171.00 301.50,189.00"/>
    </edge>
    <edge id=":C1_10" function="internal">
        <lane id=":C1_10_0" index="0" speed="8.68" length="4.31" width="3.00" shape="301.50,171.00 300.89,175.26"/>
    </edge>
    <edge id=":C1_11" function="internal">
        <lane id=":C1_11_0" index="0" speed="3.53" length="1.35" width="3.00" shape="301.50,171.00 300.75,172.12"/>
    </edge>
    <edge id=":C1_20" function="internal">
        <lane id=":C1_20_0" index="0" speed="8.68" length="12.63" width="3.00" shape="300.89,175.26 300.84,175.59 298.88,178.88 295.59,180.84 291.00,181.50"/>
    </edge>
    <edge id=":C1_21" function="internal">
        <lane id=":C1_21_0" index="0" speed="3.53" length="3.03" width="3.00" shape="300.75,172.12 300.00,172.50 299.25,172.12 298.50,171.00"/>
    </edge>
    <edge id=":C1_12" function="internal">
        <lane id=":C1_12_0" index="0" speed="7.41" length="12.10" width="3.00" shape="291.00,178.50 294.28,178.03 296.62,176.62 298.03,174.28 298.50,171.00"/>
    </edge>
    <edge id=":C1_13" function="internal">
        <lane id=":C1_13_0" index="0" speed="13.89" length="18.00" width="3.00" shape="291.00,178.50 309.00,178.50"/>
    </edge>
    <edge id=":C1_14" function="internal">
        <lane id=":C1_14_0" index="0" speed="8.68" length="4.31" width="3.00" shape="291.00,178.50 295.26,179.11"/>
    </edge>
    <edge id=":C1_15" function="internal">
        <lane id=":C1_15_0" index="0" speed="3.53" length="1.35" width="3.00" shape="291.00,178.50 292.12,179.25"/>
    </edge>
    <edge id=":C1_22" function="internal">
        <lane id=":C1_22_0" index="0" speed="8.68" length="12.63" width="3.00" shape="295.26,179.11 295.59,179.16 298.88,181.12 300.84,184.41 301.50,189.00"/>
    </edge>
    <edge id=":C1_23" function="internal">
        <lane id=":C1_23_0" index="0" speed="3.53" length="3.03" width="3.00" shape="292.12,179.25 292.50,180.00 292.12,180.75 291.00,181.50"/>
    </edge>
    <edge id=":C2_0" function="internal">
        <lane id=":C2_0_0" index="0" speed="7.41" length="12.10" width="3.00" shape="298.50,309.00 298.03,305.72 296.62,303.38 294.28,301.97 291.00,301.50"/>
    </edge>
    <edge id=":C2_1" function="internal">
        <lane id=":C2_1_0" index="0" speed="13.89" length="18.00" width="3.00" shape="298.50,309.00 298.50,291.00"/>
    </edge>
    <edge id=":C2_2" function="internal">
        <lane id=":C2_2_0" index="0" speed="8.68" length="4.31" width="3.00" shape="298.50,309.00 299.11,304.74"/>
    </edge>
    <edge id=":C2_3" function="internal">
        <lane id=":C2_3_0" index="0" speed="3.53" length="1.35" width="3.00" shape="298.50,309.00 299.25,307.88"/>
    </edge>
    <edge id=":C2_16" function="internal">
        <lane id=":C2_16_0" index="0" speed="8.68" length="12.63" width="3.00" shape="299.11,304.74 299.16,304.41 301.12,301.12 304.41,299.16 309.00,298.50"/>
    </edge>
    <edge id=":C2_17" function="internal">
        <lane id=":C2_17_0" index="0" speed="3.53" length="3.03" width="3.00" shape="299.25,307.88 300.00,307.50 300.75,307.88 301.50,309.00"/>
    </edge>
    <edge id=":C2_4" function="internal">
        <lane id=":C2_4_0" index="0" speed="7.41" length="12.10" width="3.00" shape="309.00,301.50 305.72,301.97 303.38,303.38 301.97,305.72 301.50,309.00"/>
    </edge>
    <edge id=":C2_5" function="internal">
        <lane id=":C2_5_0" index="0" speed="13.89" length="18.00" width="3.00" shape="309.00,301.50 291.00,301.50"/>
    </edge>
    <edge id=":C2_6" function="internal">
        <lane id=":C2_6_0" index="0" speed="8.68" length="4.31" width="3.00" shape="309.00,301.50 304.74,300.89"/>
    </edge>
    <edge id=":C2_7" function="internal">
        <lane id=":C2_7_0" index="0" speed="3.53" length="1.35" width="3.00" shape="309.00,301.50 307.88,300.75"/>
    </edge>
    <edge id=":C2_18" function="internal">
        <lane id=":C2_18_0" index="0" speed="8.68" length="12.63" width="3.00" shape="304.74,300.89 304.41,300.84 301.12,298.88 299.16,295.59 298.50,291.00"/>
    </edge>
    <edge id=":C2_19" function="internal">
        <lane id=":C2_19_0" index="0" speed="3.53" length="3.03" width="3.00" shape="307.88,300.75 307.50,300.00 307.88,299.25 309.00,298.50"/>
    </edge>
    <edge id=":C2_8" function="internal">
        <lane id=":C2_8_0" index="0" speed="7.41" length="12.10" width="3.00" shape="301.50,291.00 301.97,294.28 303.38,296.62 305.72,298.03 309.00,298.50"/>
    </edge>
    <edge id=":C2_9" function="internal">
        <lane id=":C2_9_0" index="0" speed="13.89" length="18.00" width="3.00" shape="301.50,291.00 301.50,309.00"/>
    </edge>
    <edge id=":C2_10" function="internal">
        <lane id=":C2_10_0" index="0" speed="8.68" length="4.31" width="3.00" shape="301.50,291.00 300.89,295.26"/>
    </edge>
    <edge id=":C2_11" function="internal">
        <lane id=":C2_11_0" index="0" speed="3.53" length="1.35" width="3.00" shape="301.50,291.00 300.75,292.12"/>
    </edge>
    <edge id=":C2_20" function="internal">
        <lane id=":C2_20_0" index="0" speed="8.68" length="12.63" width="3.00" shape="300.89,295.26 300.84,295.59 298.88,298.88 295.59,300.84 291.00,301.50"/>
    </edge>
    <edge id=":C2_21" function="internal">
        <lane id=":C2_21_0" index="0" speed="3.53" length="3.03" width="3.00" shape="300.75,292.12 300.00,292.50 299.25,292.12 298.50,291.00"/>
    </edge>
    <edge id=":C2_12" function="internal">
        <lane id=":C2_12_0" index="0" speed="7.41" length="12.10" width="3.00" shape="291.00,298.50 294.28,298.03 296.62,296.62 298.03,294.28 298.50,291.00"/>
    </edge>
    <edge id=":C2_13" function="internal">
        <lane id=":C2_13_0" index="0" speed="13.89" length="18.00" width="3.00" shape="291.00,298.50 309.00,298.50"/>
    </edge>
    <edge id=":C2_14" function="internal">
        <lane id=":C2_14_0" index="0" speed="8.68" length="4.31" width="3.00" shape="291.00,298.50 295.26,299.11"/>
    </edge>
    <edge id=":C2_15" function="internal">
        <lane id=":C2_15_0" index="0" speed="3.53" length="1.35" width="3.00" shape="291.00,298.50 292.12,299.25"/>
    </edge>
    <edge id=":C2_22" function="internal">
        <lane id=":C2_22_0" index="0" speed="8.68" length="12.63" width="3.00" shape="295.26,299.11 295.59,299.16 298.88,301.12 300.84,304.41 301.50,309.00"/>
    </edge>
    <edge id=":C2_23" function="internal">
        <lane id=":C2_23_0" index="0" speed="3.53" length="3.03" width="3.00" shape="292.12,299.25 292.50,300.00 292.12,300.75 291.00,301.50"/>
    </edge>
    <edge id=":bottom0_0" function="internal">
        <lane id=":bottom0_0_0" index="0" speed="3.53" length="4.38" width="3.00" shape="58.50,0.00 59.25,-1.12 60.00,-1.50 60.75,-1.12 61.50,0.00"/>
    </edge>
    <edge id=":bottom1_0" function="internal">
        <lane id=":bottom1_0_0" index="0" speed="3.53" length="4.38" width="3.00" shape="178.50,0.00 179.25,-1.12 180.00,-1.50 180.75,-1.12 181.50,0.00"/>
    </edge>
    <edge id=":bottom2_0" function="internal">
        <lane id=":bottom2_0_0" index="0" speed="3.53" length="4.38" width="3.00" shape="298.50,0.00 299.25,-1.12 300.00,-1.50 300.75,-1.12 301.50,0.00"/>
    </edge>
    <edge id=":left0_0" function="internal">
        <lane id=":left0_0_0" index="0" speed="3.53" length="4.38" width="3.00" shape="0.00,61.50 -1.12,60.75 -1.50,60.00 -1.12,59.25 0.00,58.50"/>
    </edge>
    <edge id=":left1_0" function="internal">
        <lane id=":left1_0_0" index="0" speed="3.53" length="4.38" width="3.00" shape="0.00,181.50 -1.12,180.75 -1.50,180.00 -1.12,179.25 0.00,178.50"/>
    </edge>
    <edge id=":left2_0" function="internal">
        <lane id=":left2_0_0" index="0" speed="3.53" length="4.38" width="3.00" shape="0.00,301.50 -1.12,300.75 -1.50,300.00 -1.12,299.25 0.00,298.50"/>
    </edge>
    <edge id=":right0_0" function="internal">
        <lane id=":right0_0_0" index="0" speed="3.53" length="4.38" width="3.00" shape="360.00,58.50 361.12,59.25 361.50,60.00 361.12,60.75 360.00,61.50"/>
    </edge>
    <edge id=":right1_0" function="internal">
        <lane id=":right1_0_0" index="0" speed="3.53" length="4.38" width="3.00" shape="360.00,178.50 361.12,179.25 361.50,180.00 361.12,180.75 360.00,181.50"/>
    </edge>
    <edge id=":right2_0" function="internal">
        <lane id=":right2_0_0" index="0" speed="3.53" length="4.38" width="3.00" shape="360.00,298.50 361.12,299.25 361.50,300.00 361.12,300.75 360.00,301.50"/>
    </edge>
    <edge id=":top0_0" function="internal">
        <lane id=":top0_0_0" index="0" speed="3.53" length="4.38" width="3.00" shape="61.50,360.00 60.75,361.12 60.00,361.50 59.25,361.12 58.50,360.00"/>
    </edge>
    <edge id=":top1_0" function="internal">
        <lane id=":top1_0_0" index="0" speed="3.53" length="4.38" width="3.00" shape="181.50,360.00 180.75,361.12 180.00,361.50 179.25,361.12 178.50,360.00"/>
    </edge>
    <edge id=":top2_0" function="internal">
        <lane id=":top2_0_0" index="0" speed="3.53" length="4.38" width="3.00" shape="301.50,360.00 300.75,361.12 300.00,361.50 299.25,361.12 298.50,360.00"/>
    </edge>

    <edge id="A0A1" from="A0" to="A1" priority="-1">
        <lane id="A0A1_0" index="0" speed="13.89" length="102.00" width="3.00" shape="61.50,69.00 61.50,171.00"/>
    </edge>
    <edge id="A0B0" from="A0" to="B0" priority="-1">
        <lane id="A0B0_0" index="0" speed="13.89" length="102.00" width="3.00" shape="69.00,58.50 171.00,58.50"/>
    </edge>
    <edge id="A0bottom0" from="A0" to="bottom0" priority="-1">
        <lane id="A0bottom0_0" index="0" speed="13.89" length="51.00" width="3.00" shape="58.50,51.00 58.50,0.00"/>
    </edge>
    <edge id="A0left0" from="A0" to="left0" priority="-1">
        <lane id="A0left0_0" index="0" speed="13.89" length="51.00" width="3.00" shape="51.00,61.50 0.00,61.50"/>
    </edge>
    <edge id="A1A0" from="A1" to="A0" priority="-1">
        <lane id="A1A0_0" index="0" speed="13.89" length="102.00" width="3.00" shape="58.50,171.00 58.50,69.00"/>
    </edge>
    <edge id="A1A2" from="A1" to="A2" priority="-1">
        <lane id="A1A2_0" index="0" speed="13.89" length="102.00" width="3.00" shape="61.50,189.00 61.50,291.00"/>
    </edge>
    <edge id="A1B1" from="A1" to="B1" priority="-1">
        <lane id="A1B1_0" index="0" speed="13.89" length="102.00" width="3.00" shape="69.00,178.50 171.00,178.50"/>
    </edge>
    <edge id="A1left1" from="A1" to="left1" priority="-1">
        <lane id="A1left1_0" index="0" speed="13.89" length="51.00" width="3.00" shape="51.00,181.50 0.00,181.50"/>
    </edge>
    <edge id="A2A1" from="A2" to="A1" priority="-1">
        <lane id="A2A1_0" index="0" speed="13.89" length="102.00" width="3.00" shape="58.50,291.00 58.50,189.00"/>
    </edge>
    <edge id="A2B2" from="A2" to="B2" priority="-1">
        <lane id="A2B2_0" index="0" speed="13.89" length="102.00" width="3.00" shape="69.00,298.50 171.00,298.50"/>
    </edge>
    <edge id="A2left2" from="A2" to="left2" priority="-1">
        <lane id="A2left2_0" index="0" speed="13.89" length="51.00" width="3.00" shape="51.00,301.50 0.00,301.50"/>
    </edge>
    <edge id="A2top0" from="A2" to="top0" priority="-1">
        <lane id="A2top0_0" index="0" speed="13.89" length="51.00" width="3.00" shape="61.50,309.00 61.50,360.00"/>
    </edge>
    <edge id="B0A0" from="B0" to="A0" priority="-1">
        <lane id="B0A0_0" index="0" speed="13.89" length="102.00" width="3.00" shape="171.00,61.50 69.00,61.50"/>
    </edge>
    <edge id="B0B1" from="B0" to="B1" priority="-1">
        <lane id="B0B1_0" index="0" speed="13.89" length="102.00" width="3.00" shape="181.50,69.00 181.50,171.00"/>
    </edge>
    <edge id="B0C0" from="B0" to="C0" priority="-1">
        <lane id="B0C0_0" index="0" speed="13.89" length="102.00" width="3.00" shape="189.00,58.50 291.00,58.50"/>
    </edge>
    <edge id="B0bottom1" from="B0" to="bottom1" priority="-1">
        <lane id="B0bottom1_0" index="0" speed="13.89" length="51.00" width="3.00" shape="178.50,51.00 178.50,0.00"/>
    </edge>
    <edge id="B1A1" from="B1" to="A1" priority="-1">
        <lane id="B1A1_0" index="0" speed="13.89" length="102.00" width="3.00" shape="171.00,181.50 69.00,181.50"/>
    </edge>
    <edge id="B1B0" from="B1" to="B0" priority="-1">
        <lane id="B1B0_0" index="0" speed="13.89" length="102.00" width="3.00" shape="178.50,171.00 178.50,69.00"/>
    </edge>
    <edge id="B1B2" from="B1" to="B2" priority="-1">
        <lane id="B1B2_0" index="0" speed="13.89" length="102.00" width="3.00" shape="181.50,189.00 181.50,291.00"/>
    </edge>
    <edge id="B1C1" from="B1" to="C1" priority="-1">
        <lane id="B1C1_0" index="0" speed="13.89" length="102.00" width="3.00" shape="189.00,178.50 291.00,178.50"/>
    </edge>
    <edge id="B2A2" from="B2" to="A2" priority="-1">
        <lane id="B2A2_0" index="0" speed="13.89" length="102.00" width="3.00" shape="171.00,301.50 69.00,301.50"/>
    </edge>
    <edge id="B2B1" from="B2" to="B1" priority="-1">
        <lane id="B2B1_0" index="0" speed="13.89" length="102.00" width="3.00" shape="178.50,291.00 178.50,189.00"/>
    </edge>
    <edge id="B2C2" from="B2" to="C2" priority="-1">
        <lane id="B2C2_0" index="0" speed="13.89" length="102.00" width="3.00" shape="189.00,298.50 291.00,298.50"/>
    </edge>
    <edge id="B2top1" from="B2" to="top1" priority="-1">
        <lane id="B2top1_0" index="0" speed="13.89" length="51.00" width="3.00" shape="181.50,309.00 181.50,360.00"/>
    </edge>
    <edge id="C0B0" from="C0" to="B0" priority="-1">
        <lane id="C0B0_0" index="0" speed="13.89" length="102.00" width="3.00" shape="291.00,61.50 189.00,61.50"/>
    </edge>
    <edge id="C0C1" from="C0" to="C1" priority="-1">
        <lane id="C0C1_0" index="0" speed="13.89" length="102.00" width="3.00" shape="301.50,69.00 301.50,171.00"/>
    </edge>
    <edge id="C0bottom2" from="C0" to="bottom2" priority="-1">
        <lane id="C0bottom2_0" index="0" speed="13.89" length="51.00" width="3.00" shape="298.50,51.00 298.50,0.00"/>
    </edge>
    <edge id="C0right0" from="C0" to="right0" priority="-1">
        <lane id="C0right0_0" index="0" speed="13.89" length="51.00" width="3.00" shape="309.00,58.50 360.00,58.50"/>
    </edge>
    <edge id="C1B1" from="C1" to="B1" priority="-1">
        <lane id="C1B1_0" index="0" speed="13.89" length="102.00" width="3.00" shape="291.00,181.50 189.00,181.50"/>
    </edge>
    <edge id="C1C0" from="C1" to="C0" priority="-1">
        <lane id="C1C0_0" index="0" speed="13.89" length="102.00" width="3.00" shape="298.50,171.00 298.50,69.00"/>
    </edge>
    <edge id="C1C2" from="C1" to="C2" priority="-1">
        <lane id="C1C2_0" index="0" speed="13.89" length="102.00" width="3.00" shape="301.50,189.00 301.50,291.00"/>
    </edge>
    <edge id="C1right1" from="C1" to="right1" priority="-1">
        <lane id="C1right1_0" index="0" speed="13.89" length="51.00" width="3.00" shape="309.00,178.50 360.00,178.50"/>
    </edge>
    <edge id="C2B2" from="C2" to="B2" priority="-1">
        <lane id="C2B2_0" index="0" speed="13.89" length="102.00" width="3.00" shape="291.00,301.50 189.00,301.50"/>
    </edge>
    <edge id="C2C1" from="C2" to="C1" priority="-1">
        <lane id="C2C1_0" index="0" speed="13.89" length="102.00" width="3.00" shape="298.50,291.00 298.50,189.00"/>
    </edge>
    <edge id="C2right2" from="C2" to="right2" priority="-1">
        <lane id="C2right2_0" index="0" speed="13.89" length="51.00" width="3.00" shape="309.00,298.50 360.00,298.50"/>
    </edge>
    <edge id="C2top2" from="C2" to="top2" priority="-1">
        <lane id="C2top2_0" index="0" speed="13.89" length="51.00" width="3.00" shape="301.50,309.00 301.50,360.00"/>
    </edge>
    <edge id="bottom0A0" from="bottom0" to="A0" priority="-1">
        <lane id="bottom0A0_0" index="0" speed="13.89" length="51.00" width="3.00" shape="61.50,0.00 61.50,51.00"/>
    </edge>
    <edge id="bottom1B0" from="bottom1" to="B0" priority="-1">
        <lane id="bottom1B0_0" index="0" speed="13.89" length="51.00" width="3.00" shape="181.50,0.00 181.50,51.00"/>
    </edge>
    <edge id="bottom2C0" from="bottom2" to="C0" priority="-1">
        <lane id="bottom2C0_0" index="0" speed="13.89" length="51.00" width="3.00" shape="301.50,0.00 301.50,51.00"/>
    </edge>
    <edge id="left0A0" from="left0" to="A0" priority="-1">
        <lane id="left0A0_0" index="0" speed="13.89" length="51.00" width="3.00" shape="0.00,58.50 51.00,58.50"/>
    </edge>
    <edge id="left1A1" from="left1" to="A1" priority="-1">
        <lane id="left1A1_0" index="0" speed="13.89" length="51.00" width="3.00" shape="0.00,178.50 51.00,178.50"/>
    </edge>
    <edge id="left2A2" from="left2" to="A2" priority="-1">
        <lane id="left2A2_0" index="0" speed="13.89" length="51.00" width="3.00" shape="0.00,298.50 51.00,298.50"/>
    </edge>
    <edge id="right0C0" from="right0" to="C0" priority="-1">
        <lane id="right0C0_0" index="0" speed="13.89" length="51.00" width="3.00" shape="360.00,61.50 309.00,61.50"/>
    </edge>
    <edge id="right1C1" from="right1" to="C1" priority="-1">
        <lane id="right1C1_0" index="0" speed="13.89" length="51.00" width="3.00" shape="360.00,181.50 309.00,181.50"/>
    </edge>
    <edge id="right2C2" from="right2" to="C2" priority="-1">
        <lane id="right2C2_0" index="0" speed="13.89" length="51.00" width="3.00" shape="360.00,301.50 309.00,301.50"/>
    </edge>
    <edge id="top0A2" from="top0" to="A2" priority="-1">
        <lane id="top0A2_0" index="0" speed="13.89" length="51.00" width="3.00" shape="58.50,360.00 58.50,309.00"/>
    </edge>
    <edge id="top1B2" from="top1" to="B2" priority="-1">
        <lane id="top1B2_0" index="0" speed="13.89" length="51.00" width="3.00" shape="178.50,360.00 178.50,309.00"/>
    </edge>
    <edge id="top2C2" from="top2" to="C2" priority="-1">
        <lane id="top2C2_0" index="0" speed="13.89" length="51.00" width="3.00" shape="298.50,360.00 298.50,309.00"/>
    </edge>

    <tlLogic id="A0" type="static" programID="0" offset="0">
        <phase duration="42" state="GGggrrrrGGggrrrr"/>
        <phase duration="3"  state="yyyyrrrryyyyrrrr"/>
        <phase duration="42" state="rrrrGGggrrrrGGgg"/>
        <phase duration="3"  state="rrrryyyyrrrryyyy"/>
    </tlLogic>
    <tlLogic id="A1" type="static" programID="0" offset="0">
        <phase duration="42" state="GGggrrrrGGggrrrr"/>
        <phase duration="3"  state="yyyyrrrryyyyrrrr"/>
        <phase duration="42" state="rrrrGGggrrrrGGgg"/>
        <phase duration="3"  state="rrrryyyyrrrryyyy"/>
    </tlLogic>
    <tlLogic id="A2" type="static" programID="0" offset="0">
        <phase duration="42" state="GGggrrrrGGggrrrr"/>
        <phase duration="3"  state="yyyyrrrryyyyrrrr"/>
        <phase duration="42" state="rrrrGGggrrrrGGgg"/>
        <phase duration="3"  state="rrrryyyyrrrryyyy"/>
    </tlLogic>
    <tlLogic id="B0" type="static" programID="0" offset="0">
        <phase duration="42" state="GGggrrrrGGggrrrr"/>
        <phase duration="3"  state="yyyyrrrryyyyrrrr"/>
        <phase duration="42" state="rrrrGGggrrrrGGgg"/>
        <phase duration="3"  state="rrrryyyyrrrryyyy"/>
    </tlLogic>
    <tlLogic id="B1" type="static" programID="0" offset="0">
        <phase duration="42" state="GGggrrrrGGggrrrr"/>
        <phase duration="3"  state="yyyyrrrryyyyrrrr"/>
        <phase duration="42" state="rrrrGGggrrrrGGgg"/>
        <phase duration="3"  state="rrrryyyyrrrryyyy"/>
    </tlLogic>
    <tlLogic id="B2" type="static" programID="0" offset="0">
        <phase duration="42" state="GGggrrrrGGggrrrr"/>
        <phase duration="3"  state="yyyyrrrryyyyrrrr"/>
        <phase duration="42" state="rrrrGGggrrrrGGgg"/>
        <phase duration="3"  state="rrrryyyyrrrryyyy"/>
    </tlLogic>
    <tlLogic id="C0" type="static" programID="0" offset="0">
        <phase duration="42" state="GGggrrrrGGggrrrr"/>
        <phase duration="3"  state="yyyyrrrryyyyrrrr"/>
        <phase duration="42" state="rrrrGGggrrrrGGgg"/>
        <phase duration="3"  state="rrrryyyyrrrryyyy"/>
    </tlLogic>
    <tlLogic id="C1" type="static" programID="0" offset="0">
        <phase duration="42" state="GGggrrrrGGggrrrr"/>
        <phase duration="3"  state="yyyyrrrryyyyrrrr"/>
        <phase duration="42" state="rrrrGGggrrrrGGgg"/>
        <phase duration="3"  state="rrrryyyyrrrryyyy"/>
    </tlLogic>
    <tlLogic id="C2" type="static" programID="0" offset="0">
        <phase duration="42" state="GGggrrrrGGggrrrr"/>
        <phase duration="3"  state="yyyyrrrryyyyrrrr"/>
        <phase duration="42" state="rrrrGGggrrrrGGgg"/>
        <phase duration="3"  state="rrrryyyyrrrryyyy"/>
    </tlLogic>
    <tlLogic id="bottom0" type="static" programID="0" offset="0">
        <phase duration="82" state="G"/>
        <phase duration="3"  state="y"/>
        <phase duration="5"  state="r"/>
    </tlLogic>
    <tlLogic id="bottom1" type="static" programID="0" offset="0">
        <phase duration="82" state="G"/>
        <phase duration="3"  state="y"/>
        <phase duration="5"  state="r"/>
    </tlLogic>
    <tlLogic id="bottom2" type="static" programID="0" offset="0">
        <phase duration="82" state="G"/>
        <phase duration="3"  state="y"/>
        <phase duration="5"  state="r"/>
    </tlLogic>
    <tlLogic id="left0" type="static" programID="0" offset="0">
        <phase duration="82" state="G"/>
        <phase duration="3"  state="y"/>
        <phase duration="5"  state="r"/>
    </tlLogic>
    <tlLogic id="left1" type="static" programID="0" offset="0">
        <phase duration="82" state="G"/>
        <phase duration="3"  state="y"/>
        <phase duration="5"  state="r"/>
    </tlLogic>
    <tlLogic id="left2" type="static" programID="0" offset="0">
        <phase duration="82" state="G"/>
        <phase duration="3"  state="y"/>
        <phase duration="5"  state="r"/>
    </tlLogic>
    <tlLogic id="right0" type="static" programID="0" offset="0">
        <phase duration="82" state="G"/>
        <phase duration="3"  state="y"/>
        <phase duration="5"  state="r"/>
    </tlLogic>
    <tlLogic id="right1" type="static" programID="0" offset="0">
        <phase duration="82" state="G"/>
        <phase duration="3"  state="y"/>
        <phase duration="5"  state="r"/>
    </tlLogic>
    <tlLogic id="right2" type="static" programID="0" offset="0">
        <phase duration="82" state="G"/>
        <phase duration="3"  state="y"/>
        <phase duration="5"  state="r"/>
    </tlLogic>
    <tlLogic id="top0" type="static" programID="0" offset="0">
        <phase duration="82" state="G"/>
        <phase duration="3"  state="y"/>
        <phase duration="5"  state="r"/>
    </tlLogic>
    <tlLogic id="top1" type="static" programID="0" offset="0">
        <phase duration="82" state="G"/>
        <phase duration="3"  state="y"/>
        <phase duration="5"  state="r"/>
    </tlLogic>
    <tlLogic id="top2" type="static" programID="0" offset="0">
        <phase duration="82" state="G"/>
        <phase duration="3"  state="y"/>
        <phase duration="5"  state="r"/>
    </tlLogic>

    <junction id="A0" type="traffic_light" x="60.00" y="60.00" incLanes="A1A0_0 B0A0_0 bottom0A0_0 left0A0_0" intLanes=":A0_0_0 :A0_1_0 :A0_16_0 :A0_17_0 :A0_4_0 :A0_5_0 :A0_18_0 :A0_19_0 :A0_8_0 :A0_9_0 :A0_20_0 :A0_21_0 :A0_12_0 :A0_13_0 :A0_22_0 :A0_23_0" shape="57.00,69.00 63.00,69.00 63.67,65.67 64.50,64.50 65.67,63.67 67.17,63.17 69.00,63.00 69.00,57.00 65.67,56.33 64.50,55.50 63.67,54.33 63.17,52.83 63.00,51.00 57.00,51.00 56.33,54.33 55.50,55.50 54.33,56.33 52.83,56.83 51.00,57.00 51.00,63.00 54.33,63.67 55.50,64.50 56.33,65.67 56.83,67.17" radius="6.00">
        <request index="0"  response="0000000000000000" foes="1000010000100000" cont="0"/>
        <request index="1"  response="0100000001000000" foes="0111110001100000" cont="0"/>
        <request index="2"  response="0100001101000000" foes="0110001111100000" cont="1"/>
        <request index="3"  response="0100001000010000" foes="0100001000010000" cont="1"/>
        <request index="4"  response="0000001000000000" foes="0100001000001000" cont="0"/>
        <request index="5"  response="0000011000000111" foes="1100011000000111" cont="0"/>
        <request index="6"  response="0011011000000110" foes="0011111000000110" cont="1"/>
        <request index="7"  response="0010000100000100" foes="0010000100000100" cont="1"/>
        <request index="8"  response="0000000000000000" foes="0010000010000100" cont="0"/>
        <request index="9"  response="0100000001000000" foes="0110000001111100" cont="0"/>
        <request index="10" response="0100000001000011" foes="1110000001100011" cont="1"/>
        <request index="11" response="0001000001000010" foes="0001000001000010" cont="1"/>
        <request index="12" response="0000000000000010" foes="0000100001000010" cont="0"/>
        <request index="13" response="0000011100000110" foes="0000011111000110" cont="0"/>
        <request index="14" response="0000011000110110" foes="0000011000111110" cont="1"/>
        <request index="15" response="0000010000100001" foes="0000010000100001" cont="1"/>
    </junction>
    <junction id="A1" type="traffic_light" x="60.00" y="180.00" incLanes="A2A1_0 B1A1_0 A0A1_0 left1A1_0" intLanes=":A1_0_0 :A1_1_0 :A1_16_0 :A1_17_0 :A1_4_0 :A1_5_0 :A1_18_0 :A1_19_0 :A1_8_0 :A1_9_0 :A1_20_0 :A1_21_0 :A1_12_0 :A1_13_0 :A1_22_0 :A1_23_0" shape="57.00,189.00 63.00,189.00 63.67,185.67 64.50,184.50 65.67,183.67 67.17,183.17 69.00,183.00 69.00,177.00 65.67,176.33 64.50,175.50 63.67,174.33 63.17,172.83 63.00,171.00 57.00,171.00 56.33,174.33 55.50,175.50 54.33,176.33 52.83,176.83 51.00,177.00 51.00,183.00 54.33,183.67 55.50,184.50 56.33,185.67 56.83,187.17" radius="6.00">
        <request index="0"  response="0000000000000000" foes="1000010000100000" cont="0"/>
        <request index="1"  response="0100000001000000" foes="0111110001100000" cont="0"/>
        <request index="2"  response="0100001101000000" foes="0110001111100000" cont="1"/>
        <request index="3"  response="0100001000010000" foes="0100001000010000" cont="1"/>
        <request index="4"  response="0000001000000000" foes="0100001000001000" cont="0"/>
        <request index="5"  response="0000011000000111" foes="1100011000000111" cont="0"/>
        <request index="6"  response="0011011000000110" foes="0011111000000110" cont="1"/>
        <request index="7"  response="0010000100000100" foes="0010000100000100" cont="1"/>
        <request index="8"  response="0000000000000000" foes="0010000010000100" cont="0"/>
        <request index="9"  response="0100000001000000" foes="0110000001111100" cont="0"/>
        <request index="10" response="0100000001000011" foes="1110000001100011" cont="1"/>
        <request index="11" response="0001000001000010" foes="0001000001000010" cont="1"/>
        <request index="12" response="0000000000000010" foes="0000100001000010" cont="0"/>
        <request index="13" response="0000011100000110" foes="0000011111000110" cont="0"/>
        <request index="14" response="0000011000110110" foes="0000011000111110" cont="1"/>
        <request index="15" response="0000010000100001" foes="0000010000100001" cont="1"/>
    </junction>
    <junction id="A2" type="traffic_light" x="60.00" y="300.00" incLanes="top0A2_0 B2A2_0 A1A2_0 left2A2_0" intLanes=":A2_0_0 :A2_1_0 :A2_16_0 :A2_17_0 :A2_4_0 :A2_5_0 :A2_18_0 :A2_19_0 :A2_8_0 :A2_9_0 :A2_20_0 :A2_21_0 :A2_12_0 :A2_13_0 :A2_22_0 :A2_23_0" shape="57.00,309.00 63.00,309.00 63.67,305.67 64.50,304.50 65.67,303.67 67.17,303.17 69.00,303.00 69.00,297.00 65.67,296.33 64.50,295.50 63.67,294.33 63.17,292.83 63.00,291.00 57.00,291.00 56.33,294.33 55.50,295.50 54.33,296.33 52.83,296.83 51.00,297.00 51.00,303.00 54.33,303.67 55.50,304.50 56.33,305.67 56.83,307.17" radius="6.00">
        <request index="0"  response="0000000000000000" foes="1000010000100000" cont="0"/>
        <request index="1"  response="0100000001000000" foes="0111110001100000" cont="0"/>
        <request index="2"  response="0100001101000000" foes="0110001111100000" cont="1"/>
        <request index="3"  response="0100001000010000" foes="0100001000010000" cont="1"/>
        <request index="4"  response="0000001000000000" foes="0100001000001000" cont="0"/>
        <request index="5"  response="0000011000000111" foes="1100011000000111" cont="0"/>
        <request index="6"  response="0011011000000110" foes="0011111000000110" cont="1"/>
        <request index="7"  response="0010000100000100" foes="0010000100000100" cont="1"/>
        <request index="8"  response="0000000000000000" foes="0010000010000100" cont="0"/>
        <request index="9"  response="0100000001000000" foes="0110000001111100" cont="0"/>
        <request index="10" response="0100000001000011" foes="1110000001100011" cont="1"/>
        <request index="11" response="0001000001000010" foes="0001000001000010" cont="1"/>
        <request index="12" response="0000000000000010" foes="0000100001000010" cont="0"/>
        <request index="13" response="0000011100000110" foes="0000011111000110" cont="0"/>
        <request index="14" response="0000011000110110" foes="0000011000111110" cont="1"/>
        <request index="15" response="0000010000100001" foes="0000010000100001" cont="1"/>
    </junction>
    <junction id="B0" type="traffic_light" x="180.00" y="60.00" incLanes="B1B0_0 C0B0_0 bottom1B0_0 A0B0_0" intLanes=":B0_0_0 :B0_1_0 :B0_16_0 :B0_17_0 :B0_4_0 :B0_5_0 :B0_18_0 :B0_19_0 :B0_8_0 :B0_9_0 :B0_20_0 :B0_21_0 :B0_12_0 :B0_13_0 :B0_22_0 :B0_23_0" shape="177.00,69.00 183.00,69.00 183.67,65.67 184.50,64.50 185.67,63.67 187.17,63.17 189.00,63.00 189.00,57.00 185.67,56.33 184.50,55.50 183.67,54.33 183.17,52.83 183.00,51.00 177.00,51.00 176.33,54.33 175.50,55.50 174.33,56.33 172.83,56.83 171.00,57.00 171.00,63.00 174.33,63.67 175.50,64.50 176.33,65.67 176.83,67.17" radius="6.00">
        <request index="0"  response="0000000000000000" foes="1000010000100000" cont="0"/>
        <request index="1"  response="0100000001000000" foes="0111110001100000" cont="0"/>
        <request index="2"  response="0100001101000000" foes="0110001111100000" cont="1"/>
        <request index="3"  response="0100001000010000" foes="0100001000010000" cont="1"/>
        <request index="4"  response="0000001000000000" foes="0100001000001000" cont="0"/>
        <request index="5"  response="0000011000000111" foes="1100011000000111" cont="0"/>
        <request index="6"  response="0011011000000110" foes="0011111000000110" cont="1"/>
        <request index="7"  response="0010000100000100" foes="0010000100000100" cont="1"/>
        <request index="8"  response="0000000000000000" foes="0010000010000100" cont="0"/>
        <request index="9"  response="0100000001000000" foes="0110000001111100" cont="0"/>
        <request index="10" response="0100000001000011" foes="1110000001100011" cont="1"/>
        <request index="11" response="0001000001000010" foes="0001000001000010" cont="1"/>
        <request index="12" response="0000000000000010" foes="0000100001000010" cont="0"/>
        <request index="13" response="0000011100000110" foes="0000011111000110" cont="0"/>
        <request index="14" response="0000011000110110" foes="0000011000111110" cont="1"/>
        <request index="15" response="0000010000100001" foes="0000010000100001" cont="1"/>
    </junction>
    <junction id="B1" type="traffic_light" x="180.00" y="180.00" incLanes="B2B1_0 C1B1_0 B0B1_0 A1B1_0" intLanes=":B1_0_0 :B1_1_0 :B1_16_0 :B1_17_0 :B1_4_0 :B1_5_0 :B1_18_0 :B1_19_0 :B1_8_0 :B1_9_0 :B1_20_0 :B1_21_0 :B1_12_0 :B1_13_0 :B1_22_0 :B1_23_0" shape="177.00,189.00 183.00,189.00 183.67,185.67 184.50,184.50 185.67,183.67 187.17,183.17 189.00,183.00 189.00,177.00 185.67,176.33 184.50,175.50 183.67,174.33 183.17,172.83 183.00,171.00 177.00,171.00 176.33,174.33 175.50,175.50 174.33,176.33 172.83,176.83 171.00,177.00 171.00,183.00 174.33,183.67 175.50,184.50 176.33,185.67 176.83,187.17" radius="6.00">
        <request index="0"  response="0000000000000000" foes="1000010000100000" cont="0"/>
        <request index="1"  response="0100000001000000" foes="0111110001100000" cont="0"/>
        <request index="2"  response="0100001101000000" foes="0110001111100000" cont="1"/>
        <request index="3"  response="0100001000010000" foes="0100001000010000" cont="1"/>
        <request index="4"  response="0000001000000000" foes="0100001000001000" cont="0"/>
        <request index="5"  response="0000011000000111" foes="1100011000000111" cont="0"/>
        <request index="6"  response="0011011000000110" foes="0011111000000110" cont="1"/>
        <request index="7"  response="0010000100000100" foes="0010000100000100" cont="1"/>
        <request index="8"  response="0000000000000000" foes="0010000010000100" cont="0"/>
        <request index="9"  response="0100000001000000" foes="0110000001111100" cont="0"/>
        <request index="10" response="0100000001000011" foes="1110000001100011" cont="1"/>
        <request index="11" response="0001000001000010" foes="0001000001000010" cont="1"/>
        <request index="12" response="0000000000000010" foes="0000100001000010" cont="0"/>
        <request index="13" response="0000011100000110" foes="0000011111000110" cont="0"/>
        <request index="14" response="0000011000110110" foes="0000011000111110" cont="1"/>
        <request index="15" response="0000010000100001" foes="0000010000100001" cont="1"/>
    </junction>
    <junction id="B2" type="traffic_light" x="180.00" y="300.00" incLanes="top1B2_0 C2B2_0 B1B2_0 A2B2_0" intLanes=":B2_0_0 :B2_1_0 :B2_16_0 :B2_17_0 :B2_4_0 :B2_5_0 :B2_18_0 :B2_19_0 :B2_8_0 :B2_9_0 :B2_20_0 :B2_21_0 :B2_12_0 :B2_13_0 :B2_22_0 :B2_23_0" shape="177.00,309.00 183.00,309.00 183.67,305.67 184.50,304.50 185.67,303.67 187.17,303.17 189.00,303.00 189.00,297.00 185.67,296.33 184.50,295.50 183.67,294.33 183.17,292.83 183.00,291.00 177.00,291.00 176.33,294.33 175.50,295.50 174.33,296.33 172.83,296.83 171.00,297.00 171.00,303.00 174.33,303.67 175.50,304.50 176.33,305.67 176.83,307.17" radius="6.00">
        <request index="0"  response="0000000000000000" foes="1000010000100000" cont="0"/>
        <request index="1"  response="0100000001000000" foes="0111110001100000" cont="0"/>
        <request index="2"  response="0100001101000000" foes="0110001111100000" cont="1"/>
        <request index="3"  response="0100001000010000" foes="0100001000010000" cont="1"/>
        <request index="4"  response="0000001000000000" foes="0100001000001000" cont="0"/>
        <request index="5"  response="0000011000000111" foes="1100011000000111" cont="0"/>
        <request index="6"  response="0011011000000110" foes="0011111000000110" cont="1"/>
        <request index="7"  response="0010000100000100" foes="0010000100000100" cont="1"/>
        <request index="8"  response="0000000000000000" foes="0010000010000100" cont="0"/>
        <request index="9"  response="0100000001000000" foes="0110000001111100" cont="0"/>
        <request index="10" response="0100000001000011" foes="1110000001100011" cont="1"/>
        <request index="11" response="0001000001000010" foes="0001000001000010" cont="1"/>
        <request index="12" response="0000000000000010" foes="0000100001000010" cont="0"/>
        <request index="13" response="0000011100000110" foes="0000011111000110" cont="0"/>
        <request index="14" response="0000011000110110" foes="0000011000111110" cont="1"/>
        <request index="15" response="0000010000100001" foes="0000010000100001" cont="1"/>
    </junction>
    <junction id="C0" type="traffic_light" x="300.00" y="60.00" incLanes="C1C0_0 right0C0_0 bottom2C0_0 B0C0_0" intLanes=":C0_0_0 :C0_1_0 :C0_16_0 :C0_17_0 :C0_4_0 :C0_5_0 :C0_18_0 :C0_19_0 :C0_8_0 :C0_9_0 :C0_20_0 :C0_21_0 :C0_12_0 :C0_13_0 :C0_22_0 :C0_23_0" shape="297.00,69.00 303.00,69.00 303.67,65.67 304.50,64.50 305.67,63.67 307.17,63.17 309.00,63.00 309.00,57.00 305.67,56.33 304.50,55.50 303.67,54.33 303.17,52.83 303.00,51.00 297.00,51.00 296.33,54.33 295.50,55.50 294.33,56.33 292.83,56.83 291.00,57.00 291.00,63.00 294.33,63.67 295.50,64.50 296.33,65.67 296.83,67.17" radius="6.00">
        <request index="0"  response="0000000000000000" foes="1000010000100000" cont="0"/>
        <request index="1"  response="0100000001000000" foes="0111110001100000" cont="0"/>
        <request index="2"  response="0100001101000000" foes="0110001111100000" cont="1"/>
        <request index="3"  response="0100001000010000" foes="0100001000010000" cont="1"/>
        <request index="4"  response="0000001000000000" foes="0100001000001000" cont="0"/>
        <request index="5"  response="0000011000000111" foes="1100011000000111" cont="0"/>
        <request index="6"  response="0011011000000110" foes="0011111000000110" cont="1"/>
        <request index="7"  response="0010000100000100" foes="0010000100000100" cont="1"/>
        <request index="8"  response="0000000000000000" foes="0010000010000100" cont="0"/>
        <request index="9"  response="0100000001000000" foes="0110000001111100" cont="0"/>
        <request index="10" response="0100000001000011" foes="1110000001100011" cont="1"/>
        <request index="11" response="0001000001000010" foes="0001000001000010" cont="1"/>
        <request index="12" response="0000000000000010" foes="0000100001000010" cont="0"/>
        <request index="13" response="0000011100000110" foes="0000011111000110" cont="0"/>
        <request index="14" response="0000011000110110" foes="0000011000111110" cont="1"/>
        <request index="15" response="0000010000100001" foes="0000010000100001" cont="1"/>
    </junction>
    <junction id="C1" type="traffic_light" x="300.00" y="180.00" incLanes="C2C1_0 right1C1_0 C0C1_0 B1C1_0" intLanes=":C1_0_0 :C1_1_0 :C1_16_0 :C1_17_0 :C1_4_0 :C1_5_0 :C1_18_0 :C1_19_0 :C1_8_0 :C1_9_0 :C1_20_0 :C1_21_0 :C1_12_0 :C1_13_0 :C1_22_0 :C1_23_0" shape="297.00,189.00 303.00,189.00 303.67,185.67 304.50,184.50 305.67,183.67 307.17,183.17 309.00,183.00 309.00,177.00 305.67,176.33 304.50,175.50 303.67,174.33 303.17,172.83 303.00,171.00 297.00,171.00 296.33,174.33 295.50,175.50 294.33,176.33 292.83,176.83 291.00,177.00 291.00,183.00 294.33,183.67 295.50,184.50 296.33,185.67 296.83,187.17" radius="6.00">
        <request index="0"  response="0000000000000000" foes="1000010000100000" cont="0"/>
        <request index="1"  response="0100000001000000" foes="0111110001100000" cont="0"/>
        <request index="2"  response="0100001101000000" foes="0110001111100000" cont="1"/>
        <request index="3"  response="0100001000010000" foes="0100001000010000" cont="1"/>
        <request index="4"  response="0000001000000000" foes="0100001000001000" cont="0"/>
        <request index="5"  response="0000011000000111" foes="1100011000000111" cont="0"/>
        <request index="6"  response="0011011000000110" foes="0011111000000110" cont="1"/>
        <request index="7"  response="0010000100000100" foes="0010000100000100" cont="1"/>
        <request index="8"  response="0000000000000000" foes="0010000010000100" cont="0"/>
        <request index="9"  response="0100000001000000" foes="0110000001111100" cont="0"/>
        <request index="10" response="0100000001000011" foes="1110000001100011" cont="1"/>
        <request index="11" response="0001000001000010" foes="0001000001000010" cont="1"/>
        <request index="12" response="0000000000000010" foes="0000100001000010" cont="0"/>
        <request index="13" response="0000011100000110" foes="0000011111000110" cont="0"/>
        <request index="14" response="0000011000110110" foes="0000011000111110" cont="1"/>
        <request index="15" response="0000010000100001" foes="0000010000100001" cont="1"/>
    </junction>
    <junction id="C2" type="traffic_light" x="300.00" y="300.00" incLanes="top2C2_0 right2C2_0 C1C2_0 B2C2_0" intLanes=":C2_0_0 :C2_1_0 :C2_16_0 :C2_17_0 :C2_4_0 :C2_5_0 :C2_18_0 :C2_19_0 :C2_8_0 :C2_9_0 :C2_20_0 :C2_21_0 :C2_12_0 :C2_13_0 :C2_22_0 :C2_23_0" shape="297.00,309.00 303.00,309.00 303.67,305.67 304.50,304.50 305.67,303.67 307.17,303.17 309.00,303.00 309.00,297.00 305.67,296.33 304.50,295.50 303.67,294.33 303.17,292.83 303.00,291.00 297.00,291.00 296.33,294.33 295.50,295.50 294.33,296.33 292.83,296.83 291.00,297.00 291.00,303.00 294.33,303.67 295.50,304.50 296.33,305.67 296.83,307.17" radius="6.00">
        <request index="0"  response="0000000000000000" foes="1000010000100000" cont="0"/>
        <request index="1"  response="0100000001000000" foes="0111110001100000" cont="0"/>
        <request index="2"  response="0100001101000000" foes="0110001111100000" cont="1"/>
        <request index="3"  response="0100001000010000" foes="0100001000010000" cont="1"/>
        <request index="4"  response="0000001000000000" foes="0100001000001000" cont="0"/>
        <request index="5"  response="0000011000000111" foes="1100011000000111" cont="0"/>
        <request index="6"  response="0011011000000110" foes="0011111000000110" cont="1"/>
        <request index="7"  response="0010000100000100" foes="0010000100000100" cont="1"/>
        <request index="8"  response="0000000000000000" foes="0010000010000100" cont="0"/>
        <request index="9"  response="0100000001000000" foes="0110000001111100" cont="0"/>
        <request index="10" response="0100000001000011" foes="1110000001100011" cont="1"/>
        <request index="11" response="0001000001000010" foes="0001000001000010" cont="1"/>
        <request index="12" response="0000000000000010" foes="0000100001000010" cont="0"/>
        <request index="13" response="0000011100000110" foes="0000011111000110" cont="0"/>
        <request index="14" response="0000011000110110" foes="0000011000111110" cont="1"/>
        <request index="15" response="0000010000100001" foes="0000010000100001" cont="1"/>
    </junction>
    <junction id="bottom0" type="traffic_light" x="60.00" y="0.00" incLanes="A0bottom0_0" intLanes=":bottom0_0_0" shape="60.00,0.00 57.00,0.00 60.00,0.00" fringe="outer">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="bottom1" type="traffic_light" x="180.00" y="0.00" incLanes="B0bottom1_0" intLanes=":bottom1_0_0" shape="180.00,0.00 177.00,0.00 180.00,0.00" fringe="outer">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="bottom2" type="traffic_light" x="300.00" y="0.00" incLanes="C0bottom2_0" intLanes=":bottom2_0_0" shape="300.00,0.00 297.00,0.00 300.00,0.00" fringe="outer">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="left0" type="traffic_light" x="0.00" y="60.00" incLanes="A0left0_0" intLanes=":left0_0_0" shape="0.00,60.00 0.00,63.00 0.00,60.00" fringe="outer">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="left1" type="traffic_light" x="0.00" y="180.00" incLanes="A1left1_0" intLanes=":left1_0_0" shape="0.00,180.00 0.00,183.00 0.00,180.00" fringe="outer">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="left2" type="traffic_light" x="0.00" y="300.00" incLanes="A2left2_0" intLanes=":left2_0_0" shape="0.00,300.00 0.00,303.00 0.00,300.00" fringe="outer">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="right0" type="traffic_light" x="360.00" y="60.00" incLanes="C0right0_0" intLanes=":right0_0_0" shape="360.00,60.00 360.00,57.00 360.00,60.00" fringe="outer">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="right1" type="traffic_light" x="360.00" y="180.00" incLanes="C1right1_0" intLanes=":right1_0_0" shape="360.00,180.00 360.00,177.00 360.00,180.00" fringe="outer">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="right2" type="traffic_light" x="360.00" y="300.00" incLanes="C2right2_0" intLanes=":right2_0_0" shape="360.00,300.00 360.00,297.00 360.00,300.00" fringe="outer">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="top0" type="traffic_light" x="60.00" y="360.00" incLanes="A2top0_0" intLanes=":top0_0_0" shape="60.00,360.00 63.00,360.00 60.00,360.00" fringe="outer">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="top1" type="traffic_light" x="180.00" y="360.00" incLanes="B2top1_0" intLanes=":top1_0_0" shape="180.00,360.00 183.00,360.00 180.00,360.00" fringe="outer">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="top2" type="traffic_light" x="300.00" y="360.00" incLanes="C2top2_0" intLanes=":top2_0_0" shape="300.00,360.00 303.00,360.00 300.00,360.00" fringe="outer">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>

    <junction id=":A0_16_0" type="internal" x="59.11" y="64.74" incLanes=":A0_2_0 bottom0A0_0" intLanes=":A0_5_0 :A0_6_0 :A0_7_0 :A0_8_0 :A0_9_0 :A0_13_0 :A0_14_0"/>
    <junction id=":A0_17_0" type="internal" x="59.25" y="67.88" incLanes=":A0_3_0 B0A0_0 bottom0A0_0 left0A0_0" intLanes=":A0_4_0 :A0_9_0 :A0_14_0"/>
    <junction id=":A0_18_0" type="internal" x="64.74" y="60.89" incLanes=":A0_6_0 left0A0_0" intLanes=":A0_1_0 :A0_2_0 :A0_9_0 :A0_10_0 :A0_11_0 :A0_12_0 :A0_13_0"/>
    <junction id=":A0_19_0" type="internal" x="67.88" y="60.75" incLanes=":A0_7_0 A1A0_0 bottom0A0_0 left0A0_0" intLanes=":A0_2_0 :A0_8_0 :A0_13_0"/>
    <junction id=":A0_20_0" type="internal" x="60.89" y="55.26" incLanes=":A0_10_0 A1A0_0" intLanes=":A0_0_0 :A0_1_0 :A0_5_0 :A0_6_0 :A0_13_0 :A0_14_0 :A0_15_0"/>
    <junction id=":A0_21_0" type="internal" x="60.75" y="52.12" incLanes=":A0_11_0 A1A0_0 B0A0_0 left0A0_0" intLanes=":A0_1_0 :A0_6_0 :A0_12_0"/>
    <junction id=":A0_22_0" type="internal" x="55.26" y="59.11" incLanes=":A0_14_0 B0A0_0" intLanes=":A0_1_0 :A0_2_0 :A0_3_0 :A0_4_0 :A0_5_0 :A0_9_0 :A0_10_0"/>
    <junction id=":A0_23_0" type="internal" x="52.12" y="59.25" incLanes=":A0_15_0 A1A0_0 B0A0_0 bottom0A0_0" intLanes=":A0_0_0 :A0_5_0 :A0_10_0"/>
    <junction id=":A1_16_0" type="internal" x="59.11" y="184.74" incLanes=":A1_2_0 A0A1_0" intLanes=":A1_5_0 :A1_6_0 :A1_7_0 :A1_8_0 :A1_9_0 :A1_13_0 :A1_14_0"/>
    <junction id=":A1_17_0" type="internal" x="59.25" y="187.88" incLanes=":A1_3_0 A0A1_0 B1A1_0 left1A1_0" intLanes=":A1_4_0 :A1_9_0 :A1_14_0"/>
    <junction id=":A1_18_0" type="internal" x="64.74" y="180.89" incLanes=":A1_6_0 left1A1_0" intLanes=":A1_1_0 :A1_2_0 :A1_9_0 :A1_10_0 :A1_11_0 :A1_12_0 :A1_13_0"/>
    <junction id=":A1_19_0" type="internal" x="67.88" y="180.75" incLanes=":A1_7_0 A0A1_0 A2A1_0 left1A1_0" intLanes=":A1_2_0 :A1_8_0 :A1_13_0"/>
    <junction id=":A1_20_0" type="internal" x="60.89" y="175.26" incLanes=":A1_10_0 A2A1_0" intLanes=":A1_0_0 :A1_1_0 :A1_5_0 :A1_6_0 :A1_13_0 :A1_14_0 :A1_15_0"/>
    <junction id=":A1_21_0" type="internal" x="60.75" y="172.12" incLanes=":A1_11_0 A2A1_0 B1A1_0 left1A1_0" intLanes=":A1_1_0 :A1_6_0 :A1_12_0"/>
    <junction id=":A1_22_0" type="internal" x="55.26" y="179.11" incLanes=":A1_14_0 B1A1_0" intLanes=":A1_1_0 :A1_2_0 :A1_3_0 :A1_4_0 :A1_5_0 :A1_9_0 :A1_10_0"/>
    <junction id=":A1_23_0" type="internal" x="52.12" y="179.25" incLanes=":A1_15_0 A0A1_0 A2A1_0 B1A1_0" intLanes=":A1_0_0 :A1_5_0 :A1_10_0"/>
    <junction id=":A2_16_0" type="internal" x="59.11" y="304.74" incLanes=":A2_2_0 A1A2_0" intLanes=":A2_5_0 :A2_6_0 :A2_7_0 :A2_8_0 :A2_9_0 :A2_13_0 :A2_14_0"/>
    <junction id=":A2_17_0" type="internal" x="59.25" y="307.88" incLanes=":A2_3_0 A1A2_0 B2A2_0 left2A2_0" intLanes=":A2_4_0 :A2_9_0 :A2_14_0"/>
    <junction id=":A2_18_0" type="internal" x="64.74" y="300.89" incLanes=":A2_6_0 left2A2_0" intLanes=":A2_1_0 :A2_2_0 :A2_9_0 :A2_10_0 :A2_11_0 :A2_12_0 :A2_13_0"/>
    <junction id=":A2_19_0" type="internal" x="67.88" y="300.75" incLanes=":A2_7_0 A1A2_0 left2A2_0 top0A2_0" intLanes=":A2_2_0 :A2_8_0 :A2_13_0"/>
    <junction id=":A2_20_0" type="internal" x="60.89" y="295.26" incLanes=":A2_10_0 top0A2_0" intLanes=":A2_0_0 :A2_1_0 :A2_5_0 :A2_6_0 :A2_13_0 :A2_14_0 :A2_15_0"/>
    <junction id=":A2_21_0" type="internal" x="60.75" y="292.12" incLanes=":A2_11_0 B2A2_0 left2A2_0 top0A2_0" intLanes=":A2_1_0 :A2_6_0 :A2_12_0"/>
    <junction id=":A2_22_0" type="internal" x="55.26" y="299.11" incLanes=":A2_14_0 B2A2_0" intLanes=":A2_1_0 :A2_2_0 :A2_3_0 :A2_4_0 :A2_5_0 :A2_9_0 :A2_10_0"/>
    <junction id=":A2_23_0" type="internal" x="52.12" y="299.25" incLanes=":A2_15_0 A1A2_0 B2A2_0 top0A2_0" intLanes=":A2_0_0 :A2_5_0 :A2_10_0"/>
    <junction id=":B0_16_0" type="internal" x="179.11" y="64.74" incLanes=":B0_2_0 bottom1B0_0" intLanes=":B0_5_0 :B0_6_0 :B0_7_0 :B0_8_0 :B0_9_0 :B0_13_0 :B0_14_0"/>
    <junction id=":B0_17_0" type="internal" x="179.25" y="67.88" incLanes=":B0_3_0 A0B0_0 C0B0_0 bottom1B0_0" intLanes=":B0_4_0 :B0_9_0 :B0_14_0"/>
    <junction id=":B0_18_0" type="internal" x="184.74" y="60.89" incLanes=":B0_6_0 A0B0_0" intLanes=":B0_1_0 :B0_2_0 :B0_9_0 :B0_10_0 :B0_11_0 :B0_12_0 :B0_13_0"/>
    <junction id=":B0_19_0" type="internal" x="187.88" y="60.75" incLanes=":B0_7_0 A0B0_0 B1B0_0 bottom1B0_0" intLanes=":B0_2_0 :B0_8_0 :B0_13_0"/>
    <junction id=":B0_20_0" type="internal" x="180.89" y="55.26" incLanes=":B0_10_0 B1B0_0" intLanes=":B0_0_0 :B0_1_0 :B0_5_0 :B0_6_0 :B0_13_0 :B0_14_0 :B0_15_0"/>
    <junction id=":B0_21_0" type="internal" x="180.75" y="52.12" incLanes=":B0_11_0 A0B0_0 B1B0_0 C0B0_0" intLanes=":B0_1_0 :B0_6_0 :B0_12_0"/>
    <junction id=":B0_22_0" type="internal" x="175.26" y="59.11" incLanes=":B0_14_0 C0B0_0" intLanes=":B0_1_0 :B0_2_0 :B0_3_0 :B0_4_0 :B0_5_0 :B0_9_0 :B0_10_0"/>
    <junction id=":B0_23_0" type="internal" x="172.12" y="59.25" incLanes=":B0_15_0 B1B0_0 C0B0_0 bottom1B0_0" intLanes=":B0_0_0 :B0_5_0 :B0_10_0"/>
    <junction id=":B1_16_0" type="internal" x="179.11" y="184.74" incLanes=":B1_2_0 B0B1_0" intLanes=":B1_5_0 :B1_6_0 :B1_7_0 :B1_8_0 :B1_9_0 :B1_13_0 :B1_14_0"/>
    <junction id=":B1_17_0" type="internal" x="179.25" y="187.88" incLanes=":B1_3_0 A1B1_0 B0B1_0 C1B1_0" intLanes=":B1_4_0 :B1_9_0 :B1_14_0"/>
    <junction id=":B1_18_0" type="internal" x="184.74" y="180.89" incLanes=":B1_6_0 A1B1_0" intLanes=":B1_1_0 :B1_2_0 :B1_9_0 :B1_10_0 :B1_11_0 :B1_12_0 :B1_13_0"/>
    <junction id=":B1_19_0" type="internal" x="187.88" y="180.75" incLanes=":B1_7_0 A1B1_0 B0B1_0 B2B1_0" intLanes=":B1_2_0 :B1_8_0 :B1_13_0"/>
    <junction id=":B1_20_0" type="internal" x="180.89" y="175.26" incLanes=":B1_10_0 B2B1_0" intLanes=":B1_0_0 :B1_1_0 :B1_5_0 :B1_6_0 :B1_13_0 :B1_14_0 :B1_15_0"/>
    <junction id=":B1_21_0" type="internal" x="180.75" y="172.12" incLanes=":B1_11_0 A1B1_0 B2B1_0 C1B1_0" intLanes=":B1_1_0 :B1_6_0 :B1_12_0"/>
    <junction id=":B1_22_0" type="internal" x="175.26" y="179.11" incLanes=":B1_14_0 C1B1_0" intLanes=":B1_1_0 :B1_2_0 :B1_3_0 :B1_4_0 :B1_5_0 :B1_9_0 :B1_10_0"/>
    <junction id=":B1_23_0" type="internal" x="172.12" y="179.25" incLanes=":B1_15_0 B0B1_0 B2B1_0 C1B1_0" intLanes=":B1_0_0 :B1_5_0 :B1_10_0"/>
    <junction id=":B2_16_0" type="internal" x="179.11" y="304.74" incLanes=":B2_2_0 B1B2_0" intLanes=":B2_5_0 :B2_6_0 :B2_7_0 :B2_8_0 :B2_9_0 :B2_13_0 :B2_14_0"/>
    <junction id=":B2_17_0" type="internal" x="179.25" y="307.88" incLanes=":B2_3_0 A2B2_0 B1B2_0 C2B2_0" intLanes=":B2_4_0 :B2_9_0 :B2_14_0"/>
    <junction id=":B2_18_0" type="internal" x="184.74" y="300.89" incLanes=":B2_6_0 A2B2_0" intLanes=":B2_1_0 :B2_2_0 :B2_9_0 :B2_10_0 :B2_11_0 :B2_12_0 :B2_13_0"/>
    <junction id=":B2_19_0" type="internal" x="187.88" y="300.75" incLanes=":B2_7_0 A2B2_0 B1B2_0 top1B2_0" intLanes=":B2_2_0 :B2_8_0 :B2_13_0"/>
    <junction id=":B2_20_0" type="internal" x="180.89" y="295.26" incLanes=":B2_10_0 top1B2_0" intLanes=":B2_0_0 :B2_1_0 :B2_5_0 :B2_6_0 :B2_13_0 :B2_14_0 :B2_15_0"/>
    <junction id=":B2_21_0" type="internal" x="180.75" y="292.12" incLanes=":B2_11_0 A2B2_0 C2B2_0 top1B2_0" intLanes=":B2_1_0 :B2_6_0 :B2_12_0"/>
    <junction id=":B2_22_0" type="internal" x="175.26" y="299.11" incLanes=":B2_14_0 C2B2_0" intLanes=":B2_1_0 :B2_2_0 :B2_3_0 :B2_4_0 :B2_5_0 :B2_9_0 :B2_10_0"/>
    <junction id=":B2_23_0" type="internal" x="172.12" y="299.25" incLanes=":B2_15_0 B1B2_0 C2B2_0 top1B2_0" intLanes=":B2_0_0 :B2_5_0 :B2_10_0"/>
    <junction id=":C0_16_0" type="internal" x="299.11" y="64.74" incLanes=":C0_2_0 bottom2C0_0" intLanes=":C0_5_0 :C0_6_0 :C0_7_0 :C0_8_0 :C0_9_0 :C0_13_0 :C0_14_0"/>
    <junction id=":C0_17_0" type="internal" x="299.25" y="67.88" incLanes=":C0_3_0 B0C0_0 bottom2C0_0 right0C0_0" intLanes=":C0_4_0 :C0_9_0 :C0_14_0"/>
    <junction id=":C0_18_0" type="internal" x="304.74" y="60.89" incLanes=":C0_6_0 B0C0_0" intLanes=":C0_1_0 :C0_2_0 :C0_9_0 :C0_10_0 :C0_11_0 :C0_12_0 :C0_13_0"/>
    <junction id=":C0_19_0" type="internal" x="307.88" y="60.75" incLanes=":C0_7_0 B0C0_0 C1C0_0 bottom2C0_0" intLanes=":C0_2_0 :C0_8_0 :C0_13_0"/>
    <junction id=":C0_20_0" type="internal" x="300.89" y="55.26" incLanes=":C0_10_0 C1C0_0" intLanes=":C0_0_0 :C0_1_0 :C0_5_0 :C0_6_0 :C0_13_0 :C0_14_0 :C0_15_0"/>
    <junction id=":C0_21_0" type="internal" x="300.75" y="52.12" incLanes=":C0_11_0 B0C0_0 C1C0_0 right0C0_0" intLanes=":C0_1_0 :C0_6_0 :C0_12_0"/>
    <junction id=":C0_22_0" type="internal" x="295.26" y="59.11" incLanes=":C0_14_0 right0C0_0" intLanes=":C0_1_0 :C0_2_0 :C0_3_0 :C0_4_0 :C0_5_0 :C0_9_0 :C0_10_0"/>
    <junction id=":C0_23_0" type="internal" x="292.12" y="59.25" incLanes=":C0_15_0 C1C0_0 bottom2C0_0 right0C0_0" intLanes=":C0_0_0 :C0_5_0 :C0_10_0"/>
    <junction id=":C1_16_0" type="internal" x="299.11" y="184.74" incLanes=":C1_2_0 C0C1_0" intLanes=":C1_5_0 :C1_6_0 :C1_7_0 :C1_8_0 :C1_9_0 :C1_13_0 :C1_14_0"/>
    <junction id=":C1_17_0" type="internal" x="299.25" y="187.88" incLanes=":C1_3_0 B1C1_0 C0C1_0 right1C1_0" intLanes=":C1_4_0 :C1_9_0 :C1_14_0"/>
    <junction id=":C1_18_0" type="internal" x="304.74" y="180.89" incLanes=":C1_6_0 B1C1_0" intLanes=":C1_1_0 :C1_2_0 :C1_9_0 :C1_10_0 :C1_11_0 :C1_12_0 :C1_13_0"/>
    <junction id=":C1_19_0" type="internal" x="307.88" y="180.75" incLanes=":C1_7_0 B1C1_0 C0C1_0 C2C1_0" intLanes=":C1_2_0 :C1_8_0 :C1_13_0"/>
    <junction id=":C1_20_0" type="internal" x="300.89" y="175.26" incLanes=":C1_10_0 C2C1_0" intLanes=":C1_0_0 :C1_1_0 :C1_5_0 :C1_6_0 :C1_13_0 :C1_14_0 :C1_15_0"/>
    <junction id=":C1_21_0" type="internal" x="300.75" y="172.12" incLanes=":C1_11_0 B1C1_0 C2C1_0 right1C1_0" intLanes=":C1_1_0 :C1_6_0 :C1_12_0"/>
    <junction id=":C1_22_0" type="internal" x="295.26" y="179.11" incLanes=":C1_14_0 right1C1_0" intLanes=":C1_1_0 :C1_2_0 :C1_3_0 :C1_4_0 :C1_5_0 :C1_9_0 :C1_10_0"/>
    <junction id=":C1_23_0" type="internal" x="292.12" y="179.25" incLanes=":C1_15_0 C0C1_0 C2C1_0 right1C1_0" intLanes=":C1_0_0 :C1_5_0 :C1_10_0"/>
    <junction id=":C2_16_0" type="internal" x="299.11" y="304.74" incLanes=":C2_2_0 C1C2_0" intLanes=":C2_5_0 :C2_6_0 :C2_7_0 :C2_8_0 :C2_9_0 :C2_13_0 :C2_14_0"/>
    <junction id=":C2_17_0" type="internal" x="299.25" y="307.88" incLanes=":C2_3_0 B2C2_0 C1C2_0 right2C2_0" intLanes=":C2_4_0 :C2_9_0 :C2_14_0"/>
    <junction id=":C2_18_0" type="internal" x="304.74" y="300.89" incLanes=":C2_6_0 B2C2_0" intLanes=":C2_1_0 :C2_2_0 :C2_9_0 :C2_10_0 :C2_11_0 :C2_12_0 :C2_13_0"/>
    <junction id=":C2_19_0" type="internal" x="307.88" y="300.75" incLanes=":C2_7_0 B2C2_0 C1C2_0 top2C2_0" intLanes=":C2_2_0 :C2_8_0 :C2_13_0"/>
    <junction id=":C2_20_0" type="internal" x="300.89" y="295.26" incLanes=":C2_10_0 top2C2_0" intLanes=":C2_0_0 :C2_1_0 :C2_5_0 :C2_6_0 :C2_13_0 :C2_14_0 :C2_15_0"/>
    <junction id=":C2_21_0" type="internal" x="300.75" y="292.12" incLanes=":C2_11_0 B2C2_0 right2C2_0 top2C2_0" intLanes=":C2_1_0 :C2_6_0 :C2_12_0"/>
    <junction id=":C2_22_0" type="internal" x="295.26" y="299.11" incLanes=":C2_14_0 right2C2_0" intLanes=":C2_1_0 :C2_2_0 :C2_3_0 :C2_4_0 :C2_5_0 :C2_9_0 :C2_10_0"/>
    <junction id=":C2_23_0" type="internal" x="292.12" y="299.25" incLanes=":C2_15_0 C1C2_0 right2C2_0 top2C2_0" intLanes=":C2_0_0 :C2_5_0 :C2_10_0"/>

    <connection from="A0A1" to="A1B1" fromLane="0" toLane="0" via=":A1_8_0" tl="A1" linkIndex="8" dir="r" state="O"/>
    <connection from="A0A1" to="A1A2" fromLane="0" toLane="0" via=":A1_9_0" tl="A1" linkIndex="9" dir="s" state="O"/>
    <connection from="A0A1" to="A1left1" fromLane="0" toLane="0" via=":A1_10_0" tl="A1" linkIndex="10" dir="l" state="o"/>
    <connection from="A0A1" to="A1A0" fromLane="0" toLane="0" via=":A1_11_0" tl="A1" linkIndex="11" dir="t" state="o"/>
    <connection from="A0B0" to="B0bottom1" fromLane="0" toLane="0" via=":B0_12_0" tl="B0" linkIndex="12" dir="r" state="o"/>
    <connection from="A0B0" to="B0C0" fromLane="0" toLane="0" via=":B0_13_0" tl="B0" linkIndex="13" dir="s" state="o"/>
    <connection from="A0B0" to="B0B1" fromLane="0" toLane="0" via=":B0_14_0" tl="B0" linkIndex="14" dir="l" state="o"/>
    <connection from="A0B0" to="B0A0" fromLane="0" toLane="0" via=":B0_15_0" tl="B0" linkIndex="15" dir="t" state="o"/>
    <connection from="A0bottom0" to="bottom0A0" fromLane="0" toLane="0" via=":bottom0_0_0" tl="bottom0" linkIndex="0" dir="t" state="O"/>
    <connection from="A0left0" to="left0A0" fromLane="0" toLane="0" via=":left0_0_0" tl="left0" linkIndex="0" dir="t" state="O"/>
    <connection from="A1A0" to="A0left0" fromLane="0" toLane="0" via=":A0_0_0" tl="A0" linkIndex="0" dir="r" state="O"/>
    <connection from="A1A0" to="A0bottom0" fromLane="0" toLane="0" via=":A0_1_0" tl="A0" linkIndex="1" dir="s" state="O"/>
    <connection from="A1A0" to="A0B0" fromLane="0" toLane="0" via=":A0_2_0" tl="A0" linkIndex="2" dir="l" state="o"/>
    <connection from="A1A0" to="A0A1" fromLane="0" toLane="0" via=":A0_3_0" tl="A0" linkIndex="3" dir="t" state="o"/>
    <connection from="A1A2" to="A2B2" fromLane="0" toLane="0" via=":A2_8_0" tl="A2" linkIndex="8" dir="r" state="O"/>
    <connection from="A1A2" to="A2top0" fromLane="0" toLane="0" via=":A2_9_0" tl="A2" linkIndex="9" dir="s" state="O"/>
    <connection from="A1A2" to="A2left2" fromLane="0" toLane="0" via=":A2_10_0" tl="A2" linkIndex="10" dir="l" state="o"/>
    <connection from="A1A2" to="A2A1" fromLane="0" toLane="0" via=":A2_11_0" tl="A2" linkIndex="11" dir="t" state="o"/>
    <connection from="A1B1" to="B1B0" fromLane="0" toLane="0" via=":B1_12_0" tl="B1" linkIndex="12" dir="r" state="o"/>
    <connection from="A1B1" to="B1C1" fromLane="0" toLane="0" via=":B1_13_0" tl="B1" linkIndex="13" dir="s" state="o"/>
    <connection from="A1B1" to="B1B2" fromLane="0" toLane="0" via=":B1_14_0" tl="B1" linkIndex="14" dir="l" state="o"/>
    <connection from="A1B1" to="B1A1" fromLane="0" toLane="0" via=":B1_15_0" tl="B1" linkIndex="15" dir="t" state="o"/>
    <connection from="A1left1" to="left1A1" fromLane="0" toLane="0" via=":left1_0_0" tl="left1" linkIndex="0" dir="t" state="O"/>
    <connection from="A2A1" to="A1left1" fromLane="0" toLane="0" via=":A1_0_0" tl="A1" linkIndex="0" dir="r" state="O"/>
    <connection from="A2A1" to="A1A0" fromLane="0" toLane="0" via=":A1_1_0" tl="A1" linkIndex="1" dir="s" state="O"/>
    <connection from="A2A1" to="A1B1" fromLane="0" toLane="0" via=":A1_2_0" tl="A1" linkIndex="2" dir="l" state="o"/>
    <connection from="A2A1" to="A1A2" fromLane="0" toLane="0" via=":A1_3_0" tl="A1" linkIndex="3" dir="t" state="o"/>
    <connection from="A2B2" to="B2B1" fromLane="0" toLane="0" via=":B2_12_0" tl="B2" linkIndex="12" dir="r" state="o"/>
    <connection from="A2B2" to="B2C2" fromLane="0" toLane="0" via=":B2_13_0" tl="B2" linkIndex="13" dir="s" state="o"/>
    <connection from="A2B2" to="B2top1" fromLane="0" toLane="0" via=":B2_14_0" tl="B2" linkIndex="14" dir="l" state="o"/>
    <connection from="A2B2" to="B2A2" fromLane="0" toLane="0" via=":B2_15_0" tl="B2" linkIndex="15" dir="t" state="o"/>
    <connection from="A2left2" to="left2A2" fromLane="0" toLane="0" via=":left2_0_0" tl="left2" linkIndex="0" dir="t" state="O"/>
    <connection from="A2top0" to="top0A2" fromLane="0" toLane="0" via=":top0_0_0" tl="top0" linkIndex="0" dir="t" state="O"/>
    <connection from="B0A0" to="A0A1" fromLane="0" toLane="0" via=":A0_4_0" tl="A0" linkIndex="4" dir="r" state="o"/>
    <connection from="B0A0" to="A0left0" fromLane="0" toLane="0" via=":A0_5_0" tl="A0" linkIndex="5" dir="s" state="o"/>
    <connection from="B0A0" to="A0bottom0" fromLane="0" toLane="0" via=":A0_6_0" tl="A0" linkIndex="6" dir="l" state="o"/>
    <connection from="B0A0" to="A0B0" fromLane="0" toLane="0" via=":A0_7_0" tl="A0" linkIndex="7" dir="t" state="o"/>
    <connection from="B0B1" to="B1C1" fromLane="0" toLane="0" via=":B1_8_0" tl="B1" linkIndex="8" dir="r" state="O"/>
    <connection from="B0B1" to="B1B2" fromLane="0" toLane="0" via=":B1_9_0" tl="B1" linkIndex="9" dir="s" state="O"/>
    <connection from="B0B1" to="B1A1" fromLane="0" toLane="0" via=":B1_10_0" tl="B1" linkIndex="10" dir="l" state="o"/>
    <connection from="B0B1" to="B1B0" fromLane="0" toLane="0" via=":B1_11_0" tl="B1" linkIndex="11" dir="t" state="o"/>
    <connection from="B0C0" to="C0bottom2" fromLane="0" toLane="0" via=":C0_12_0" tl="C0" linkIndex="12" dir="r" state="o"/>
    <connection from="B0C0" to="C0right0" fromLane="0" toLane="0" via=":C0_13_0" tl="C0" linkIndex="13" dir="s" state="o"/>
    <connection from="B0C0" to="C0C1" fromLane="0" toLane="0" via=":C0_14_0" tl="C0" linkIndex="14" dir="l" state="o"/>
    <connection from="B0C0" to="C0B0" fromLane="0" toLane="0" via=":C0_15_0" tl="C0" linkIndex="15" dir="t" state="o"/>
    <connection from="B0bottom1" to="bottom1B0" fromLane="0" toLane="0" via=":bottom1_0_0" tl="bottom1" linkIndex="0" dir="t" state="O"/>
    <connection from="B1A1" to="A1A2" fromLane="0" toLane="0" via=":A1_4_0" tl="A1" linkIndex="4" dir="r" state="o"/>
    <connection from="B1A1" to="A1left1" fromLane="0" toLane="0" via=":A1_5_0" tl="A1" linkIndex="5" dir="s" state="o"/>
    <connection from="B1A1" to="A1A0" fromLane="0" toLane="0" via=":A1_6_0" tl="A1" linkIndex="6" dir="l" state="o"/>
    <connection from="B1A1" to="A1B1" fromLane="0" toLane="0" via=":A1_7_0" tl="A1" linkIndex="7" dir="t" state="o"/>
    <connection from="B1B0" to="B0A0" fromLane="0" toLane="0" via=":B0_0_0" tl="B0" linkIndex="0" dir="r" state="O"/>
    <connection from="B1B0" to="B0bottom1" fromLane="0" toLane="0" via=":B0_1_0" tl="B0" linkIndex="1" dir="s" state="O"/>
    <connection from="B1B0" to="B0C0" fromLane="0" toLane="0" via=":B0_2_0" tl="B0" linkIndex="2" dir="l" state="o"/>
    <connection from="B1B0" to="B0B1" fromLane="0" toLane="0" via=":B0_3_0" tl="B0" linkIndex="3" dir="t" state="o"/>
    <connection from="B1B2" to="B2C2" fromLane="0" toLane="0" via=":B2_8_0" tl="B2" linkIndex="8" dir="r" state="O"/>
    <connection from="B1B2" to="B2top1" fromLane="0" toLane="0" via=":B2_9_0" tl="B2" linkIndex="9" dir="s" state="O"/>
    <connection from="B1B2" to="B2A2" fromLane="0" toLane="0" via=":B2_10_0" tl="B2" linkIndex="10" dir="l" state="o"/>
    <connection from="B1B2" to="B2B1" fromLane="0" toLane="0" via=":B2_11_0" tl="B2" linkIndex="11" dir="t" state="o"/>
    <connection from="B1C1" to="C1C0" fromLane="0" toLane="0" via=":C1_12_0" tl="C1" linkIndex="12" dir="r" state="o"/>
    <connection from="B1C1" to="C1right1" fromLane="0" toLane="0" via=":C1_13_0" tl="C1" linkIndex="13" dir="s" state="o"/>
    <connection from="B1C1" to="C1C2" fromLane="0" toLane="0" via=":C1_14_0" tl="C1" linkIndex="14" dir="l" state="o"/>
    <connection from="B1C1" to="C1B1" fromLane="0" toLane="0" via=":C1_15_0" tl="C1" linkIndex="15" dir="t" state="o"/>
    <connection from="B2A2" to="A2top0" fromLane="0" toLane="0" via=":A2_4_0" tl="A2" linkIndex="4" dir="r" state="o"/>
    <connection from="B2A2" to="A2left2" fromLane="0" toLane="0" via=":A2_5_0" tl="A2" linkIndex="5" dir="s" state="o"/>
    <connection from="B2A2" to="A2A1" fromLane="0" toLane="0" via=":A2_6_0" tl="A2" linkIndex="6" dir="l" state="o"/>
    <connection from="B2A2" to="A2B2" fromLane="0" toLane="0" via=":A2_7_0" tl="A2" linkIndex="7" dir="t" state="o"/>
    <connection from="B2B1" to="B1A1" fromLane="0" toLane="0" via=":B1_0_0" tl="B1" linkIndex="0" dir="r" state="O"/>
    <connection from="B2B1" to="B1B0" fromLane="0" toLane="0" via=":B1_1_0" tl="B1" linkIndex="1" dir="s" state="O"/>
    <connection from="B2B1" to="B1C1" fromLane="0" toLane="0" via=":B1_2_0" tl="B1" linkIndex="2" dir="l" state="o"/>
    <connection from="B2B1" to="B1B2" fromLane="0" toLane="0" via=":B1_3_0" tl="B1" linkIndex="3" dir="t" state="o"/>
    <connection from="B2C2" to="C2C1" fromLane="0" toLane="0" via=":C2_12_0" tl="C2" linkIndex="12" dir="r" state="o"/>
    <connection from="B2C2" to="C2right2" fromLane="0" toLane="0" via=":C2_13_0" tl="C2" linkIndex="13" dir="s" state="o"/>
    <connection from="B2C2" to="C2top2" fromLane="0" toLane="0" via=":C2_14_0" tl="C2" linkIndex="14" dir="l" state="o"/>
    <connection from="B2C2" to="C2B2" fromLane="0" toLane="0" via=":C2_15_0" tl="C2" linkIndex="15" dir="t" state="o"/>
    <connection from="B2top1" to="top1B2" fromLane="0" toLane="0" via=":top1_0_0" tl="top1" linkIndex="0" dir="t" state="O"/>
    <connection from="C0B0" to="B0B1" fromLane="0" toLane="0" via=":B0_4_0" tl="B0" linkIndex="4" dir="r" state="o"/>
    <connection from="C0B0" to="B0A0" fromLane="0" toLane="0" via=":B0_5_0" tl="B0" linkIndex="5" dir="s" state="o"/>
    <connection from="C0B0" to="B0bottom1" fromLane="0" toLane="0" via=":B0_6_0" tl="B0" linkIndex="6" dir="l" state="o"/>
    <connection from="C0B0" to="B0C0" fromLane="0" toLane="0" via=":B0_7_0" tl="B0" linkIndex="7" dir="t" state="o"/>
    <connection from="C0C1" to="C1right1" fromLane="0" toLane="0" via=":C1_8_0" tl="C1" linkIndex="8" dir="r" state="O"/>
    <connection from="C0C1" to="C1C2" fromLane="0" toLane="0" via=":C1_9_0" tl="C1" linkIndex="9" dir="s" state="O"/>
    <connection from="C0C1" to="C1B1" fromLane="0" toLane="0" via=":C1_10_0" tl="C1" linkIndex="10" dir="l" state="o"/>
    <connection from="C0C1" to="C1C0" fromLane="0" toLane="0" via=":C1_11_0" tl="C1" linkIndex="11" dir="t" state="o"/>
    <connection from="C0bottom2" to="bottom2C0" fromLane="0" toLane="0" via=":bottom2_0_0" tl="bottom2" linkIndex="0" dir="t" state="O"/>
    <connection from="C0right0" to="right0C0" fromLane="0" toLane="0" via=":right0_0_0" tl="right0" linkIndex="0" dir="t" state="O"/>
    <connection from="C1B1" to="B1B2" fromLane="0" toLane="0" via=":B1_4_0" tl="B1" linkIndex="4" dir="r" state="o"/>
    <connection from="C1B1" to="B1A1" fromLane="0" toLane="0" via=":B1_5_0" tl="B1" linkIndex="5" dir="s" state="o"/>
    <connection from="C1B1" to="B1B0" fromLane="0" toLane="0" via=":B1_6_0" tl="B1" linkIndex="6" dir="l" state="o"/>
    <connection from="C1B1" to="B1C1" fromLane="0" toLane="0" via=":B1_7_0" tl="B1" linkIndex="7" dir="t" state="o"/>
    <connection from="C1C0" to="C0B0" fromLane="0" toLane="0" via=":C0_0_0" tl="C0" linkIndex="0" dir="r" state="O"/>
    <connection from="C1C0" to="C0bottom2" fromLane="0" toLane="0" via=":C0_1_0" tl="C0" linkIndex="1" dir="s" state="O"/>
    <connection from="C1C0" to="C0right0" fromLane="0" toLane="0" via=":C0_2_0" tl="C0" linkIndex="2" dir="l" state="o"/>
    <connection from="C1C0" to="C0C1" fromLane="0" toLane="0" via=":C0_3_0" tl="C0" linkIndex="3" dir="t" state="o"/>
    <connection from="C1C2" to="C2right2" fromLane="0" toLane="0" via=":C2_8_0" tl="C2" linkIndex="8" dir="r" state="O"/>
    <connection from="C1C2" to="C2top2" fromLane="0" toLane="0" via=":C2_9_0" tl="C2" linkIndex="9" dir="s" state="O"/>
    <connection from="C1C2" to="C2B2" fromLane="0" toLane="0" via=":C2_10_0" tl="C2" linkIndex="10" dir="l" state="o"/>
    <connection from="C1C2" to="C2C1" fromLane="0" toLane="0" via=":C2_11_0" tl="C2" linkIndex="11" dir="t" state="o"/>
    <connection from="C1right1" to="right1C1" fromLane="0" toLane="0" via=":right1_0_0" tl="right1" linkIndex="0" dir="t" state="O"/>
    <connection from="C2B2" to="B2top1" fromLane="0" toLane="0" via=":B2_4_0" tl="B2" linkIndex="4" dir="r" state="o"/>
    <connection from="C2B2" to="B2A2" fromLane="0" toLane="0" via=":B2_5_0" tl="B2" linkIndex="5" dir="s" state="o"/>
    <connection from="C2B2" to="B2B1" fromLane="0" toLane="0" via=":B2_6_0" tl="B2" linkIndex="6" dir="l" state="o"/>
    <connection from="C2B2" to="B2C2" fromLane="0" toLane="0" via=":B2_7_0" tl="B2" linkIndex="7" dir="t" state="o"/>
    <connection from="C2C1" to="C1B1" fromLane="0" toLane="0" via=":C1_0_0" tl="C1" linkIndex="0" dir="r" state="O"/>
    <connection from="C2C1" to="C1C0" fromLane="0" toLane="0" via=":C1_1_0" tl="C1" linkIndex="1" dir="s" state="O"/>
    <connection from="C2C1" to="C1right1" fromLane="0" toLane="0" via=":C1_2_0" tl="C1" linkIndex="2" dir="l" state="o"/>
    <connection from="C2C1" to="C1C2" fromLane="0" toLane="0" via=":C1_3_0" tl="C1" linkIndex="3" dir="t" state="o"/>
    <connection from="C2right2" to="right2C2" fromLane="0" toLane="0" via=":right2_0_0" tl="right2" linkIndex="0" dir="t" state="O"/>
    <connection from="C2top2" to="top2C2" fromLane="0" toLane="0" via=":top2_0_0" tl="top2" linkIndex="0" dir="t" state="O"/>
    <connection from="bottom0A0" to="A0B0" fromLane="0" toLane="0" via=":A0_8_0" tl="A0" linkIndex="8" dir="r" state="O"/>
    <connection from="bottom0A0" to="A0A1" fromLane="0" toLane="0" via=":A0_9_0" tl="A0" linkIndex="9" dir="s" state="O"/>
    <connection from="bottom0A0" to="A0left0" fromLane="0" toLane="0" via=":A0_10_0" tl="A0" linkIndex="10" dir="l" state="o"/>
    <connection from="bottom0A0" to="A0bottom0" fromLane="0" toLane="0" via=":A0_11_0" tl="A0" linkIndex="11" dir="t" state="o"/>
    <connection from="bottom1B0" to="B0C0" fromLane="0" toLane="0" via=":B0_8_0" tl="B0" linkIndex="8" dir="r" state="O"/>
    <connection from="bottom1B0" to="B0B1" fromLane="0" toLane="0" via=":B0_9_0" tl="B0" linkIndex="9" dir="s" state="O"/>
    <connection from="bottom1B0" to="B0A0" fromLane="0" toLane="0" via=":B0_10_0" tl="B0" linkIndex="10" dir="l" state="o"/>
    <connection from="bottom1B0" to="B0bottom1" fromLane="0" toLane="0" via=":B0_11_0" tl="B0" linkIndex="11" dir="t" state="o"/>
    <connection from="bottom2C0" to="C0right0" fromLane="0" toLane="0" via=":C0_8_0" tl="C0" linkIndex="8" dir="r" state="O"/>
    <connection from="bottom2C0" to="C0C1" fromLane="0" toLane="0" via=":C0_9_0" tl="C0" linkIndex="9" dir="s" state="O"/>
    <connection from="bottom2C0" to="C0B0" fromLane="0" toLane="0" via=":C0_10_0" tl="C0" linkIndex="10" dir="l" state="o"/>
    <connection from="bottom2C0" to="C0bottom2" fromLane="0" toLane="0" via=":C0_11_0" tl="C0" linkIndex="11" dir="t" state="o"/>
    <connection from="left0A0" to="A0bottom0" fromLane="0" toLane="0" via=":A0_12_0" tl="A0" linkIndex="12" dir="r" state="o"/>
    <connection from="left0A0" to="A0B0" fromLane="0" toLane="0" via=":A0_13_0" tl="A0" linkIndex="13" dir="s" state="o"/>
    <connection from="left0A0" to="A0A1" fromLane="0" toLane="0" via=":A0_14_0" tl="A0" linkIndex="14" dir="l" state="o"/>
    <connection from="left0A0" to="A0left0" fromLane="0" toLane="0" via=":A0_15_0" tl="A0" linkIndex="15" dir="t" state="o"/>
    <connection from="left1A1" to="A1A0" fromLane="0" toLane="0" via=":A1_12_0" tl="A1" linkIndex="12" dir="r" state="o"/>
    <connection from="left1A1" to="A1B1" fromLane="0" toLane="0" via=":A1_13_0" tl="A1" linkIndex="13" dir="s" state="o"/>
    <connection from="left1A1" to="A1A2" fromLane="0" toLane="0" via=":A1_14_0" tl="A1" linkIndex="14" dir="l" state="o"/>
    <connection from="left1A1" to="A1left1" fromLane="0" toLane="0" via=":A1_15_0" tl="A1" linkIndex="15" dir="t" state="o"/>
    <connection from="left2A2" to="A2A1" fromLane="0" toLane="0" via=":A2_12_0" tl="A2" linkIndex="12" dir="r" state="o"/>
    <connection from="left2A2" to="A2B2" fromLane="0" toLane="0" via=":A2_13_0" tl="A2" linkIndex="13" dir="s" state="o"/>
    <connection from="left2A2" to="A2top0" fromLane="0" toLane="0" via=":A2_14_0" tl="A2" linkIndex="14" dir="l" state="o"/>
    <connection from="left2A2" to="A2left2" fromLane="0" toLane="0" via=":A2_15_0" tl="A2" linkIndex="15" dir="t" state="o"/>
    <connection from="right0C0" to="C0C1" fromLane="0" toLane="0" via=":C0_4_0" tl="C0" linkIndex="4" dir="r" state="o"/>
    <connection from="right0C0" to="C0B0" fromLane="0" toLane="0" via=":C0_5_0" tl="C0" linkIndex="5" dir="s" state="o"/>
    <connection from="right0C0" to="C0bottom2" fromLane="0" toLane="0" via=":C0_6_0" tl="C0" linkIndex="6" dir="l" state="o"/>
    <connection from="right0C0" to="C0right0" fromLane="0" toLane="0" via=":C0_7_0" tl="C0" linkIndex="7" dir="t" state="o"/>
    <connection from="right1C1" to="C1C2" fromLane="0" toLane="0" via=":C1_4_0" tl="C1" linkIndex="4" dir="r" state="o"/>
    <connection from="right1C1" to="C1B1" fromLane="0" toLane="0" via=":C1_5_0" tl="C1" linkIndex="5" dir="s" state="o"/>
    <connection from="right1C1" to="C1C0" fromLane="0" toLane="0" via=":C1_6_0" tl="C1" linkIndex="6" dir="l" state="o"/>
    <connection from="right1C1" to="C1right1" fromLane="0" toLane="0" via=":C1_7_0" tl="C1" linkIndex="7" dir="t" state="o"/>
    <connection from="right2C2" to="C2top2" fromLane="0" toLane="0" via=":C2_4_0" tl="C2" linkIndex="4" dir="r" state="o"/>
    <connection from="right2C2" to="C2B2" fromLane="0" toLane="0" via=":C2_5_0" tl="C2" linkIndex="5" dir="s" state="o"/>
    <connection from="right2C2" to="C2C1" fromLane="0" toLane="0" via=":C2_6_0" tl="C2" linkIndex="6" dir="l" state="o"/>
    <connection from="right2C2" to="C2right2" fromLane="0" toLane="0" via=":C2_7_0" tl="C2" linkIndex="7" dir="t" state="o"/>
    <connection from="top0A2" to="A2left2" fromLane="0" toLane="0" via=":A2_0_0" tl="A2" linkIndex="0" dir="r" state="O"/>
    <connection from="top0A2" to="A2A1" fromLane="0" toLane="0" via=":A2_1_0" tl="A2" linkIndex="1" dir="s" state="O"/>
    <connection from="top0A2" to="A2B2" fromLane="0" toLane="0" via=":A2_2_0" tl="A2" linkIndex="2" dir="l" state="o"/>
    <connection from="top0A2" to="A2top0" fromLane="0" toLane="0" via=":A2_3_0" tl="A2" linkIndex="3" dir="t" state="o"/>
    <connection from="top1B2" to="B2A2" fromLane="0" toLane="0" via=":B2_0_0" tl="B2" linkIndex="0" dir="r" state="O"/>
    <connection from="top1B2" to="B2B1" fromLane="0" toLane="0" via=":B2_1_0" tl="B2" linkIndex="1" dir="s" state="O"/>
    <connection from="top1B2" to="B2C2" fromLane="0" toLane="0" via=":B2_2_0" tl="B2" linkIndex="2" dir="l" state="o"/>
    <connection from="top1B2" to="B2top1" fromLane="0" toLane="0" via=":B2_3_0" tl="B2" linkIndex="3" dir="t" state="o"/>
    <connection from="top2C2" to="C2B2" fromLane="0" toLane="0" via=":C2_0_0" tl="C2" linkIndex="0" dir="r" state="O"/>
    <connection from="top2C2" to="C2C1" fromLane="0" toLane="0" via=":C2_1_0" tl="C2" linkIndex="1" dir="s" state="O"/>
    <connection from="top2C2" to="C2right2" fromLane="0" toLane="0" via=":C2_2_0" tl="C2" linkIndex="2" dir="l" state="o"/>
    <connection from="top2C2" to="C2top2" fromLane="0" toLane="0" via=":C2_3_0" tl="C2" linkIndex="3" dir="t" state="o"/>

    <connection from=":A0_0" to="A0left0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A0_1" to="A0bottom0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A0_2" to="A0B0" fromLane="0" toLane="0" via=":A0_16_0" dir="l" state="m"/>
    <connection from=":A0_16" to="A0B0" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":A0_3" to="A0A1" fromLane="0" toLane="0" via=":A0_17_0" dir="t" state="m"/>
    <connection from=":A0_17" to="A0A1" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":A0_4" to="A0A1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A0_5" to="A0left0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A0_6" to="A0bottom0" fromLane="0" toLane="0" via=":A0_18_0" dir="l" state="m"/>
    <connection from=":A0_18" to="A0bottom0" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":A0_7" to="A0B0" fromLane="0" toLane="0" via=":A0_19_0" dir="t" state="m"/>
    <connection from=":A0_19" to="A0B0" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":A0_8" to="A0B0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A0_9" to="A0A1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A0_10" to="A0left0" fromLane="0" toLane="0" via=":A0_20_0" dir="l" state="m"/>
    <connection from=":A0_20" to="A0left0" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":A0_11" to="A0bottom0" fromLane="0" toLane="0" via=":A0_21_0" dir="t" state="m"/>
    <connection from=":A0_21" to="A0bottom0" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":A0_12" to="A0bottom0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A0_13" to="A0B0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A0_14" to="A0A1" fromLane="0" toLane="0" via=":A0_22_0" dir="l" state="m"/>
    <connection from=":A0_22" to="A0A1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":A0_15" to="A0left0" fromLane="0" toLane="0" via=":A0_23_0" dir="t" state="m"/>
    <connection from=":A0_23" to="A0left0" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":A1_0" to="A1left1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A1_1" to="A1A0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A1_2" to="A1B1" fromLane="0" toLane="0" via=":A1_16_0" dir="l" state="m"/>
    <connection from=":A1_16" to="A1B1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":A1_3" to="A1A2" fromLane="0" toLane="0" via=":A1_17_0" dir="t" state="m"/>
    <connection from=":A1_17" to="A1A2" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":A1_4" to="A1A2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A1_5" to="A1left1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A1_6" to="A1A0" fromLane="0" toLane="0" via=":A1_18_0" dir="l" state="m"/>
    <connection from=":A1_18" to="A1A0" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":A1_7" to="A1B1" fromLane="0" toLane="0" via=":A1_19_0" dir="t" state="m"/>
    <connection from=":A1_19" to="A1B1" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":A1_8" to="A1B1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A1_9" to="A1A2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A1_10" to="A1left1" fromLane="0" toLane="0" via=":A1_20_0" dir="l" state="m"/>
    <connection from=":A1_20" to="A1left1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":A1_11" to="A1A0" fromLane="0" toLane="0" via=":A1_21_0" dir="t" state="m"/>
    <connection from=":A1_21" to="A1A0" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":A1_12" to="A1A0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A1_13" to="A1B1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A1_14" to="A1A2" fromLane="0" toLane="0" via=":A1_22_0" dir="l" state="m"/>
    <connection from=":A1_22" to="A1A2" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":A1_15" to="A1left1" fromLane="0" toLane="0" via=":A1_23_0" dir="t" state="m"/>
    <connection from=":A1_23" to="A1left1" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":A2_0" to="A2left2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A2_1" to="A2A1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A2_2" to="A2B2" fromLane="0" toLane="0" via=":A2_16_0" dir="l" state="m"/>
    <connection from=":A2_16" to="A2B2" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":A2_3" to="A2top0" fromLane="0" toLane="0" via=":A2_17_0" dir="t" state="m"/>
    <connection from=":A2_17" to="A2top0" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":A2_4" to="A2top0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A2_5" to="A2left2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A2_6" to="A2A1" fromLane="0" toLane="0" via=":A2_18_0" dir="l" state="m"/>
    <connection from=":A2_18" to="A2A1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":A2_7" to="A2B2" fromLane="0" toLane="0" via=":A2_19_0" dir="t" state="m"/>
    <connection from=":A2_19" to="A2B2" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":A2_8" to="A2B2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A2_9" to="A2top0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A2_10" to="A2left2" fromLane="0" toLane="0" via=":A2_20_0" dir="l" state="m"/>
    <connection from=":A2_20" to="A2left2" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":A2_11" to="A2A1" fromLane="0" toLane="0" via=":A2_21_0" dir="t" state="m"/>
    <connection from=":A2_21" to="A2A1" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":A2_12" to="A2A1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A2_13" to="A2B2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A2_14" to="A2top0" fromLane="0" toLane="0" via=":A2_22_0" dir="l" state="m"/>
    <connection from=":A2_22" to="A2top0" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":A2_15" to="A2left2" fromLane="0" toLane="0" via=":A2_23_0" dir="t" state="m"/>
    <connection from=":A2_23" to="A2left2" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":B0_0" to="B0A0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B0_1" to="B0bottom1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B0_2" to="B0C0" fromLane="0" toLane="0" via=":B0_16_0" dir="l" state="m"/>
    <connection from=":B0_16" to="B0C0" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":B0_3" to="B0B1" fromLane="0" toLane="0" via=":B0_17_0" dir="t" state="m"/>
    <connection from=":B0_17" to="B0B1" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":B0_4" to="B0B1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B0_5" to="B0A0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B0_6" to="B0bottom1" fromLane="0" toLane="0" via=":B0_18_0" dir="l" state="m"/>
    <connection from=":B0_18" to="B0bottom1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":B0_7" to="B0C0" fromLane="0" toLane="0" via=":B0_19_0" dir="t" state="m"/>
    <connection from=":B0_19" to="B0C0" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":B0_8" to="B0C0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B0_9" to="B0B1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B0_10" to="B0A0" fromLane="0" toLane="0" via=":B0_20_0" dir="l" state="m"/>
    <connection from=":B0_20" to="B0A0" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":B0_11" to="B0bottom1" fromLane="0" toLane="0" via=":B0_21_0" dir="t" state="m"/>
    <connection from=":B0_21" to="B0bottom1" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":B0_12" to="B0bottom1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B0_13" to="B0C0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B0_14" to="B0B1" fromLane="0" toLane="0" via=":B0_22_0" dir="l" state="m"/>
    <connection from=":B0_22" to="B0B1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":B0_15" to="B0A0" fromLane="0" toLane="0" via=":B0_23_0" dir="t" state="m"/>
    <connection from=":B0_23" to="B0A0" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":B1_0" to="B1A1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B1_1" to="B1B0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B1_2" to="B1C1" fromLane="0" toLane="0" via=":B1_16_0" dir="l" state="m"/>
    <connection from=":B1_16" to="B1C1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":B1_3" to="B1B2" fromLane="0" toLane="0" via=":B1_17_0" dir="t" state="m"/>
    <connection from=":B1_17" to="B1B2" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":B1_4" to="B1B2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B1_5" to="B1A1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B1_6" to="B1B0" fromLane="0" toLane="0" via=":B1_18_0" dir="l" state="m"/>
    <connection from=":B1_18" to="B1B0" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":B1_7" to="B1C1" fromLane="0" toLane="0" via=":B1_19_0" dir="t" state="m"/>
    <connection from=":B1_19" to="B1C1" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":B1_8" to="B1C1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B1_9" to="B1B2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B1_10" to="B1A1" fromLane="0" toLane="0" via=":B1_20_0" dir="l" state="m"/>
    <connection from=":B1_20" to="B1A1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":B1_11" to="B1B0" fromLane="0" toLane="0" via=":B1_21_0" dir="t" state="m"/>
    <connection from=":B1_21" to="B1B0" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":B1_12" to="B1B0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B1_13" to="B1C1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B1_14" to="B1B2" fromLane="0" toLane="0" via=":B1_22_0" dir="l" state="m"/>
    <connection from=":B1_22" to="B1B2" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":B1_15" to="B1A1" fromLane="0" toLane="0" via=":B1_23_0" dir="t" state="m"/>
    <connection from=":B1_23" to="B1A1" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":B2_0" to="B2A2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B2_1" to="B2B1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B2_2" to="B2C2" fromLane="0" toLane="0" via=":B2_16_0" dir="l" state="m"/>
    <connection from=":B2_16" to="B2C2" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":B2_3" to="B2top1" fromLane="0" toLane="0" via=":B2_17_0" dir="t" state="m"/>
    <connection from=":B2_17" to="B2top1" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":B2_4" to="B2top1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B2_5" to="B2A2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B2_6" to="B2B1" fromLane="0" toLane="0" via=":B2_18_0" dir="l" state="m"/>
    <connection from=":B2_18" to="B2B1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":B2_7" to="B2C2" fromLane="0" toLane="0" via=":B2_19_0" dir="t" state="m"/>
    <connection from=":B2_19" to="B2C2" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":B2_8" to="B2C2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B2_9" to="B2top1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B2_10" to="B2A2" fromLane="0" toLane="0" via=":B2_20_0" dir="l" state="m"/>
    <connection from=":B2_20" to="B2A2" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":B2_11" to="B2B1" fromLane="0" toLane="0" via=":B2_21_0" dir="t" state="m"/>
    <connection from=":B2_21" to="B2B1" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":B2_12" to="B2B1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B2_13" to="B2C2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B2_14" to="B2top1" fromLane="0" toLane="0" via=":B2_22_0" dir="l" state="m"/>
    <connection from=":B2_22" to="B2top1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":B2_15" to="B2A2" fromLane="0" toLane="0" via=":B2_23_0" dir="t" state="m"/>
    <connection from=":B2_23" to="B2A2" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":C0_0" to="C0B0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C0_1" to="C0bottom2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C0_2" to="C0right0" fromLane="0" toLane="0" via=":C0_16_0" dir="l" state="m"/>
    <connection from=":C0_16" to="C0right0" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C0_3" to="C0C1" fromLane="0" toLane="0" via=":C0_17_0" dir="t" state="m"/>
    <connection from=":C0_17" to="C0C1" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":C0_4" to="C0C1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C0_5" to="C0B0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C0_6" to="C0bottom2" fromLane="0" toLane="0" via=":C0_18_0" dir="l" state="m"/>
    <connection from=":C0_18" to="C0bottom2" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C0_7" to="C0right0" fromLane="0" toLane="0" via=":C0_19_0" dir="t" state="m"/>
    <connection from=":C0_19" to="C0right0" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":C0_8" to="C0right0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C0_9" to="C0C1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C0_10" to="C0B0" fromLane="0" toLane="0" via=":C0_20_0" dir="l" state="m"/>
    <connection from=":C0_20" to="C0B0" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C0_11" to="C0bottom2" fromLane="0" toLane="0" via=":C0_21_0" dir="t" state="m"/>
    <connection from=":C0_21" to="C0bottom2" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":C0_12" to="C0bottom2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C0_13" to="C0right0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C0_14" to="C0C1" fromLane="0" toLane="0" via=":C0_22_0" dir="l" state="m"/>
    <connection from=":C0_22" to="C0C1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C0_15" to="C0B0" fromLane="0" toLane="0" via=":C0_23_0" dir="t" state="m"/>
    <connection from=":C0_23" to="C0B0" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":C1_0" to="C1B1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C1_1" to="C1C0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C1_2" to="C1right1" fromLane="0" toLane="0" via=":C1_16_0" dir="l" state="m"/>
    <connection from=":C1_16" to="C1right1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C1_3" to="C1C2" fromLane="0" toLane="0" via=":C1_17_0" dir="t" state="m"/>
    <connection from=":C1_17" to="C1C2" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":C1_4" to="C1C2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C1_5" to="C1B1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C1_6" to="C1C0" fromLane="0" toLane="0" via=":C1_18_0" dir="l" state="m"/>
    <connection from=":C1_18" to="C1C0" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C1_7" to="C1right1" fromLane="0" toLane="0" via=":C1_19_0" dir="t" state="m"/>
    <connection from=":C1_19" to="C1right1" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":C1_8" to="C1right1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C1_9" to="C1C2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C1_10" to="C1B1" fromLane="0" toLane="0" via=":C1_20_0" dir="l" state="m"/>
    <connection from=":C1_20" to="C1B1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C1_11" to="C1C0" fromLane="0" toLane="0" via=":C1_21_0" dir="t" state="m"/>
    <connection from=":C1_21" to="C1C0" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":C1_12" to="C1C0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C1_13" to="C1right1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C1_14" to="C1C2" fromLane="0" toLane="0" via=":C1_22_0" dir="l" state="m"/>
    <connection from=":C1_22" to="C1C2" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C1_15" to="C1B1" fromLane="0" toLane="0" via=":C1_23_0" dir="t" state="m"/>
    <connection from=":C1_23" to="C1B1" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":C2_0" to="C2B2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C2_1" to="C2C1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C2_2" to="C2right2" fromLane="0" toLane="0" via=":C2_16_0" dir="l" state="m"/>
    <connection from=":C2_16" to="C2right2" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C2_3" to="C2top2" fromLane="0" toLane="0" via=":C2_17_0" dir="t" state="m"/>
    <connection from=":C2_17" to="C2top2" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":C2_4" to="C2top2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C2_5" to="C2B2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C2_6" to="C2C1" fromLane="0" toLane="0" via=":C2_18_0" dir="l" state="m"/>
    <connection from=":C2_18" to="C2C1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C2_7" to="C2right2" fromLane="0" toLane="0" via=":C2_19_0" dir="t" state="m"/>
    <connection from=":C2_19" to="C2right2" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":C2_8" to="C2right2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C2_9" to="C2top2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C2_10" to="C2B2" fromLane="0" toLane="0" via=":C2_20_0" dir="l" state="m"/>
    <connection from=":C2_20" to="C2B2" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C2_11" to="C2C1" fromLane="0" toLane="0" via=":C2_21_0" dir="t" state="m"/>
    <connection from=":C2_21" to="C2C1" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":C2_12" to="C2C1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C2_13" to="C2right2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C2_14" to="C2top2" fromLane="0" toLane="0" via=":C2_22_0" dir="l" state="m"/>
    <connection from=":C2_22" to="C2top2" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C2_15" to="C2B2" fromLane="0" toLane="0" via=":C2_23_0" dir="t" state="m"/>
    <connection from=":C2_23" to="C2B2" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":bottom0_0" to="bottom0A0" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":bottom1_0" to="bottom1B0" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":bottom2_0" to="bottom2C0" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":left0_0" to="left0A0" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":left1_0" to="left1A1" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":left2_0" to="left2A2" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":right0_0" to="right0C0" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":right1_0" to="right1C1" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":right2_0" to="right2C2" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":top0_0" to="top0A2" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":top1_0" to="top1B2" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":top2_0" to="top2C2" fromLane="0" toLane="0" dir="t" state="M"/>

</net>
